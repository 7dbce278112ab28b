#pragma once
// One interface for the packets of both protocols, as DynamixelSDK's packet handler: the Bus
// encodes instructions and finds statuses through it and never asks which protocol it speaks.
// Protocol1PacketHandler and Protocol2PacketHandler (packet_handler.cpp) are the two classes.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "executor/dynamixel/protocol1.hpp"
#include "robot/servo_model.hpp"

namespace scara::executor {

class PacketHandler {
 public:
  virtual ~PacketHandler() = default;
  virtual robot::Protocol protocol() const = 0;

  // Encoders, into out (its contents replaced, its capacity kept).
  virtual void encode_ping(std::vector<std::uint8_t>& out, std::uint8_t id) const = 0;
  virtual void encode_read(std::vector<std::uint8_t>& out, std::uint8_t id, std::uint16_t address,
                           std::uint16_t length) const = 0;
  virtual void encode_write(std::vector<std::uint8_t>& out, std::uint8_t id, std::uint16_t address,
                            std::span<const std::uint8_t> data) const = 0;
  virtual void encode_sync_write(std::vector<std::uint8_t>& out, std::uint16_t address, std::uint16_t data_length,
                                 std::span<const SyncWriteEntry> entries) const = 0;
  //! Precondition: the protocol has SYNC_READ (2.0).
  virtual void encode_sync_read(std::vector<std::uint8_t>& out, std::uint16_t address, std::uint16_t data_length,
                                std::span<const std::uint8_t> ids) const = 0;

  //! Data bytes of a PING status: none in 1.0; model number and firmware version in 2.0.
  virtual std::size_t ping_data_bytes() const = 0;
  //! Bytes on the wire of a status with this many data bytes (2.0: without stuffing).
  virtual std::size_t status_bytes(std::size_t data) const = 0;

  //! Bytes received, in arrival order.
  virtual void feed(std::span<const std::uint8_t> bytes) = 0;
  //! The next valid status packet (code = its error byte or field); instructions are skipped.
  virtual std::optional<Packet> next_status() = 0;
  //! Parser failures so far: checksum or CRC failures and bytes that formed no packet.
  virtual std::size_t damage_count() const = 0;
};

//! The handler of a protocol, with a parser of its own.
std::unique_ptr<PacketHandler> make_packet_handler(robot::Protocol protocol);

}  // namespace scara::executor
