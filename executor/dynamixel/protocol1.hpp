#pragma once
// Dynamixel Protocol 1.0 packets (docs/dynamixel.md): encoding, checksum, status error
// bits, a resynchronising byte-stream parser and bus timing derived from the baud rate.
//
//   instruction: FF FF ID LEN INSTR P1..PN CHK     status: FF FF ID LEN ERR P1..PN CHK
//   LEN = N + 2, CHK = ~(ID + LEN + INSTR/ERR + P1 + ... + PN) & 0xFF
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "executor/dynamixel/bytes.hpp"

namespace scara::executor {

inline constexpr std::uint8_t kBroadcastId = 0xFE;
inline constexpr std::uint8_t kMaxServoId = 253;
//! Header, ID, LEN and checksum: the bytes of a packet without parameters and code.
inline constexpr std::size_t kPacketOverhead = 5;

enum class Instruction : std::uint8_t {
  ping = 0x01,
  read = 0x02,
  write = 0x03,
  reg_write = 0x04,
  action = 0x05,
  factory_reset = 0x06,
  sync_write = 0x83,
  bulk_read = 0x92,
};

//! The instruction's name, or "unknown".
std::string instruction_name(std::uint8_t code);

//! Bits of a status packet's error byte.
enum StatusErrorBit : std::uint8_t {
  kErrorInputVoltage = 0x01,
  kErrorAngleLimit = 0x02,
  kErrorOverheating = 0x04,
  kErrorRange = 0x08,
  kErrorChecksum = 0x10,
  kErrorOverload = 0x20,
  kErrorInstruction = 0x40,
};

//! "overload+overheating" for the set bits, "none" for 0.
std::string describe_status_error(std::uint8_t error);

//! Checksum over ID, LEN, code and parameters (everything between FF FF and CHK).
std::uint8_t packet_checksum(std::span<const std::uint8_t> id_to_last_parameter);

//! One packet: an instruction (code = instruction) or a status (code = error byte).
struct Packet {
  std::uint8_t id = 0;
  std::uint8_t code = 0;
  std::vector<std::uint8_t> parameters;

  //! Bytes on the wire: 6 + parameter count.
  std::size_t wire_size() const { return kPacketOverhead + 1 + parameters.size(); }
};

//! The most parameters a packet's one-byte LEN (parameters + 2) can count.
inline constexpr std::size_t kMaxParameters = 253;

//! Precondition: parameters.size() <= kMaxParameters.
std::vector<std::uint8_t> encode_packet(const Packet& packet);

std::vector<std::uint8_t> encode_ping(std::uint8_t id);
std::vector<std::uint8_t> encode_read(std::uint8_t id, std::uint8_t address, std::uint8_t length);
std::vector<std::uint8_t> encode_write(std::uint8_t id, std::uint8_t address, std::span<const std::uint8_t> data);

//! One servo's part of a SYNC_WRITE: its ID and exactly the common length of data bytes.
struct SyncWriteEntry {
  std::uint8_t id = 0;
  std::vector<std::uint8_t> data;
};
//! Precondition: every entry holds data_length bytes.
std::vector<std::uint8_t> encode_sync_write(std::uint8_t address, std::uint8_t data_length,
                                            std::span<const SyncWriteEntry> entries);

//! One servo's part of a BULK_READ (MX only).
struct BulkReadEntry {
  std::uint8_t id = 0;
  std::uint8_t address = 0;
  std::uint8_t length = 0;
};
std::vector<std::uint8_t> encode_bulk_read(std::span<const BulkReadEntry> entries);

//! The encoders of every cycle writing into out (its contents replaced, its capacity kept), so
//! that the streaming loop reuses one buffer.
void encode_read(std::vector<std::uint8_t>& out, std::uint8_t id, std::uint8_t address, std::uint8_t length);
void encode_sync_write(std::vector<std::uint8_t>& out, std::uint8_t address, std::uint8_t data_length,
                       std::span<const SyncWriteEntry> entries);

//! Byte-stream parser that finds packets in whatever arrives, garbage included.
//!
//! Contract: feed() bytes in arrival order; next() returns each complete packet once. Bytes
//! before an FF FF header are discarded and counted. A packet whose checksum fails is counted
//! as corrupt and scanning restarts one byte after its first FF, so a real packet hidden
//! behind a false header is still found (resynchronisation).
class PacketParser {
 public:
  void feed(std::span<const std::uint8_t> bytes);
  //! The next complete, checksum-valid packet, if one has arrived.
  std::optional<Packet> next();
  //! Packets whose checksum failed since construction.
  std::size_t corrupt_count() const { return corrupt_; }
  //! Bytes thrown away while looking for a header.
  std::size_t discarded_bytes() const { return discarded_; }
  //! Bytes held, waiting for the rest of a packet.
  std::size_t pending_bytes() const { return buffer_.size(); }
  void clear() { buffer_.clear(); }

 private:
  std::vector<std::uint8_t> buffer_;
  std::size_t corrupt_ = 0;
  std::size_t discarded_ = 0;
};

//! A servo's side of the link: frames instructions the way servo firmware does.
//!
//! Unlike PacketParser (the host's), it never resynchronises inside a packet: a packet whose
//! checksum fails is consumed whole and returned flagged, for a status with the Checksum Error
//! bit; and a partial packet is dropped when no byte has arrived for kReceiveTimeoutS (the
//! firmware's receive timeout), so a too-large length byte swallows only what follows it closely.
class InstructionReceiver {
 public:
  //! Servo firmware drops a partial packet after 100 ms without a byte (docs/dynamixel.md, Packets).
  static constexpr double kReceiveTimeoutS = 0.1;
  struct Frame {
    Packet packet;
    bool checksum_ok = true;
  };
  //! Bytes that arrived at t_s (seconds on any monotonic clock).
  void feed(std::span<const std::uint8_t> bytes, double t_s);
  //! The next complete packet, checksum-valid or not.
  std::optional<Frame> next();
  //! Partial packets dropped by the receive timeout.
  std::size_t timed_out_count() const { return timed_out_; }
  std::size_t pending_bytes() const { return buffer_.size(); }

 private:
  std::vector<std::uint8_t> buffer_;
  double last_byte_s_ = 0;
  std::size_t timed_out_ = 0;
};

//! Time on the wire of a number of bytes at a baud rate, 8N1 (10 bits per byte), in µs.
double wire_time_us(std::size_t bytes, int baud_rate);

//! Everything that decides how long a reply may take.
struct ReplyTiming {
  int baud_rate = 1000000;
  int return_delay_us = 500;   //!< the servo's Return Delay Time (address 5 × 2 µs)
  int turnaround_us = 3000;    //!< USB and OS latency allowance (FTDI latency timer 1 ms + slack)
};

//! Longest wait for a reply: instruction and reply on the wire, return delay and turnaround, µs.
double reply_timeout_us(std::size_t instruction_bytes, std::size_t reply_bytes, const ReplyTiming& timing);

}  // namespace scara::executor
