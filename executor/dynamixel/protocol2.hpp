#pragma once
// Dynamixel Protocol 2.0 packets (docs/dynamixel.md, Protocol 2.0): encoding with byte
// stuffing, CRC-16, the status error field, and resynchronising byte-stream framing.
//
//   FF FF FD 00 ID LEN_L LEN_H INSTR [ERR] P1..PN CRC_L CRC_H
//   LEN = bytes after it (instruction, error, stuffed parameters, CRC); the CRC covers every
//   byte before it, header included, after stuffing. Status packets have INSTR = 0x55 and ERR.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "executor/dynamixel/protocol1.hpp"  // SyncWriteEntry, shared by both protocols

namespace scara::executor::protocol2 {

inline constexpr std::uint8_t kBroadcastId = 0xFE;
inline constexpr std::uint8_t kMaxServoId = 252;
inline constexpr std::uint8_t kStatusInstruction = 0x55;
//! Header, reserved byte, ID, LEN, instruction and CRC: a packet's bytes around its parameters.
inline constexpr std::size_t kInstructionOverhead = 10;
//! The same for a status packet, which adds the error byte.
inline constexpr std::size_t kStatusOverhead = 11;
//! Longest LEN this side accepts: our packets are far shorter, and a damaged LEN field must not
//! make the parser wait for 64 KiB that never come (an assumption, not from the e-Manual).
inline constexpr std::size_t kMaxLength = 1024;

enum class Instruction : std::uint8_t {
  ping = 0x01,
  read = 0x02,
  write = 0x03,
  reg_write = 0x04,
  action = 0x05,
  factory_reset = 0x06,
  reboot = 0x08,
  sync_read = 0x82,
  sync_write = 0x83,
  bulk_read = 0x92,
};

//! The instruction's name ("SYNC_READ"), or "unknown".
std::string instruction_name(std::uint8_t code);

//! The status error field: bit 7 is the Alert (the Hardware Error Status register says why),
//! bits 0-6 an error number about the instruction.
inline constexpr std::uint8_t kAlertBit = 0x80;
enum class ErrorNumber : std::uint8_t {
  none = 0,
  result_fail = 1,
  instruction = 2,
  crc = 3,
  data_range = 4,
  data_length = 5,
  data_limit = 6,
  access = 7,
};
inline ErrorNumber error_number(std::uint8_t error) { return static_cast<ErrorNumber>(error & 0x7F); }

//! "alert+CRC error", "data range error", "none".
std::string describe_status_error(std::uint8_t error);

//! CRC-16 of the e-Manual: polynomial 0x8005, initial value 0, not reflected, no final XOR.
std::uint16_t crc16(std::span<const std::uint8_t> bytes);

//! Byte stuffing: an FD after FF FF gets another FD (applied to instruction..parameters).
std::vector<std::uint8_t> stuff(std::span<const std::uint8_t> bytes);
//! The inverse: FF FF FD FD becomes FF FF FD.
std::vector<std::uint8_t> unstuff(std::span<const std::uint8_t> bytes);
//! The same into out (its contents replaced, its capacity kept).
void unstuff(std::span<const std::uint8_t> bytes, std::vector<std::uint8_t>& out);

//! One packet: an instruction, or a status (instruction = kStatusInstruction, with error).
struct Packet {
  std::uint8_t id = 0;
  std::uint8_t instruction = 0;
  std::uint8_t error = 0;                 //!< status packets only
  std::vector<std::uint8_t> parameters;   //!< unstuffed
  bool is_status() const { return instruction == kStatusInstruction; }
};

std::vector<std::uint8_t> encode_packet(const Packet& packet);

std::vector<std::uint8_t> encode_ping(std::uint8_t id);
std::vector<std::uint8_t> encode_read(std::uint8_t id, std::uint16_t address, std::uint16_t length);
std::vector<std::uint8_t> encode_write(std::uint8_t id, std::uint16_t address, std::span<const std::uint8_t> data);
std::vector<std::uint8_t> encode_status(std::uint8_t id, std::uint8_t error, std::span<const std::uint8_t> data);

//! Precondition: every entry holds data_length bytes.
std::vector<std::uint8_t> encode_sync_write(std::uint16_t address, std::uint16_t data_length,
                                            std::span<const SyncWriteEntry> entries);
//! Each listed servo answers in the listed order with data_length bytes from address.
std::vector<std::uint8_t> encode_sync_read(std::uint16_t address, std::uint16_t data_length,
                                           std::span<const std::uint8_t> ids);

struct BulkReadEntry {
  std::uint8_t id = 0;
  std::uint16_t address = 0;
  std::uint16_t length = 0;
};
std::vector<std::uint8_t> encode_bulk_read(std::span<const BulkReadEntry> entries);

//! The encoders of every cycle writing into out (its contents replaced, its capacity kept), so
//! that the streaming loop reuses one buffer.
void encode_read(std::vector<std::uint8_t>& out, std::uint8_t id, std::uint16_t address, std::uint16_t length);
void encode_sync_write(std::vector<std::uint8_t>& out, std::uint16_t address, std::uint16_t data_length,
                       std::span<const SyncWriteEntry> entries);
void encode_sync_read(std::vector<std::uint8_t>& out, std::uint16_t address, std::uint16_t data_length,
                      std::span<const std::uint8_t> ids);

//! Byte-stream framing of Protocol 2.0 packets.
//!
//! Contract: feed() bytes in arrival order; next() returns each complete packet once.
//! - resynchronise (the host's parser): bytes before a header are discarded and counted; a
//!   packet whose CRC fails is counted as corrupt and scanning restarts one byte after its
//!   header, so a real packet behind a false header is still found.
//! - consume (a servo's receiver): a packet whose CRC fails is consumed whole and returned
//!   flagged, to be answered with the CRC error; a partial packet is dropped after a receive
//!   timeout without a byte (feed() with times).
class PacketFramer {
 public:
  enum class Mode { resynchronise, consume };
  struct Frame {
    Packet packet;
    bool crc_ok = true;
  };
  //! Servo firmware drops a partial packet after this long without a byte (assumed as for 1.0).
  static constexpr double kReceiveTimeoutS = 0.1;

  explicit PacketFramer(Mode mode = Mode::resynchronise) : mode_(mode) {}
  void feed(std::span<const std::uint8_t> bytes, double t_s = 0);
  //! The next complete packet; in resynchronise mode only CRC-valid ones.
  std::optional<Frame> next();
  std::size_t corrupt_count() const { return corrupt_; }
  std::size_t discarded_bytes() const { return discarded_; }
  std::size_t timed_out_count() const { return timed_out_; }
  std::size_t pending_bytes() const { return buffer_.size(); }

 private:
  void drop(std::size_t n);
  Mode mode_;
  std::vector<std::uint8_t> buffer_;
  std::vector<std::uint8_t> body_;  //!< the packet being unstuffed, reused
  double last_byte_s_ = 0;
  std::size_t corrupt_ = 0;
  std::size_t discarded_ = 0;
  std::size_t timed_out_ = 0;
};

}  // namespace scara::executor::protocol2
