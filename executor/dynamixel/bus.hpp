#pragma once
// Dynamixel transactions on a serial port, Protocol 1.0 or 2.0: one instruction out, its status
// (or, for a SYNC_READ, each listed servo's) back within a timeout derived from the baud rate,
// the packet sizes and the servo's return delay.
#include <array>
#include <cstddef>
#include <deque>
#include <memory>
#include <optional>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "executor/dynamixel/packet_handler.hpp"
#include "executor/dynamixel/protocol1.hpp"
#include "executor/dynamixel/serial_port.hpp"
#include "base/expected.hpp"
#include "robot/servo_model.hpp"

namespace scara::executor {

//! Why a transaction has no status packet.
struct BusFailure {
  enum class Kind {
    timeout,  //!< nothing valid arrived in time (silent servo, or every reply lost)
    corrupt,  //!< bytes arrived but no checksum-valid status from this ID
    io,       //!< the port failed
  };
  Kind kind = Kind::timeout;
  std::uint8_t id = 0;
  std::string port_error;  //!< io: what the port met, e.g. "read: Input/output error"
  std::string describe() const;
};

//! A status packet's contents.
struct StatusReply {
  std::uint8_t error = 0;            //!< 1.0: StatusErrorBit mask; 2.0: the error field (alert bit, error number)
  std::vector<std::uint8_t> data;    //!< parameters (READ: the bytes read)
};

//! A status error as text in the protocol's terms ("overload", "alert (hardware error)").
std::string describe_status_error(robot::Protocol protocol, std::uint8_t error);
//! Whether a status error says our instruction arrived damaged (1.0 Checksum Error bit, 2.0 CRC error).
bool instruction_damaged(robot::Protocol protocol, std::uint8_t error);

//! Bytes on the wire, for the bus budget.
struct BusTraffic {
  std::size_t bytes_out = 0;
  std::size_t bytes_in = 0;
};

class Bus {
 public:
  Bus(SerialPort& port, const ReplyTiming& timing, robot::Protocol protocol = robot::Protocol::v1)
      : port_(port), timing_(timing), packets_(make_packet_handler(protocol)) {}

  robot::Protocol protocol() const { return packets_->protocol(); }
  //! PING: answered whatever the status return level (2.0: the data is model number and firmware).
  Expected<StatusReply, BusFailure> ping(std::uint8_t id);
  //! READ of length bytes from address; the reply's data holds exactly length bytes.
  Expected<StatusReply, BusFailure> read(std::uint8_t id, std::uint16_t address, std::uint16_t length);
  //! A WRITE; when expect_reply is false (status return level < 2) only the send is checked.
  Expected<StatusReply, BusFailure> write(std::uint8_t id, std::uint16_t address, std::span<const std::uint8_t> data,
                                          bool expect_reply = true);
  //! SYNC_WRITE to the broadcast ID: no reply. False on an I/O error (port_error() says which).
  bool sync_write(std::uint16_t address, std::uint16_t data_length, std::span<const SyncWriteEntry> entries);
  //! Protocol 2.0 SYNC_READ: each listed servo answers in the listed order; one result per ID,
  //! in that order, valid until the next transaction. A servo that does not answer can hold
  //! back those listed after it.
  std::span<Expected<StatusReply, BusFailure>> sync_read(std::uint16_t address, std::uint16_t length,
                                                         std::span<const std::uint8_t> ids);

  //! Bytes written and read since construction.
  const BusTraffic& traffic() const { return traffic_; }
  const ReplyTiming& timing() const { return timing_; }
  //! Replies from id that came after their transaction's timeout (parsed, never flushed
  //! unseen), each matched to the instruction it answers.
  std::size_t late_replies(std::uint8_t id) const { return late_replies_[id]; }
  //! What the port met at the last I/O failure.
  const std::string& port_error() const { return port_.last_error(); }
  void set_return_delay_us(int us) { timing_.return_delay_us = us; }
  void set_turnaround_us(int us) { timing_.turnaround_us = us; }

 private:
  //! error_without_data: a status with an error and no data is an answer too (a 2.0 PING that
  //! failed carries no model number), not a reply of the wrong length.
  Expected<StatusReply, BusFailure> transact(std::uint8_t id, const std::vector<std::uint8_t>& packet,
                                             std::size_t reply_parameters, bool error_without_data = false);
  //! Sends packet and collects the statuses of the listed servos, in the bus's order, each with
  //! reply_parameters data bytes; one result per ID, in results_.
  std::span<Expected<StatusReply, BusFailure>> exchange(const std::vector<std::uint8_t>& packet,
                                                        std::span<const std::uint8_t> ids, std::size_t reply_parameters,
                                                        bool error_without_data = false);
  //! Reads and parses what arrived since the last transaction, counting late replies; false on
  //! an I/O error.
  bool take_late_replies(std::span<std::uint8_t> buffer);
  static constexpr int kMaxLateChunks = 16;
  //! Bytes taken from the port per read: more than a cycle's replies.
  static constexpr std::size_t kReadChunkBytes = 512;
  //! The instruction a status answers (see transact), or none when no instruction of its servo waits.
  std::optional<std::uint64_t> match(const Packet& status);
  //! Records an instruction sent that expects a status.
  void expect_reply(std::uint8_t id, std::uint64_t seq);
  struct Waiting {
    std::uint8_t id;
    std::uint64_t seq;
    MonotonicClock::time_point sent;
  };
  //! A reply older than this is not waited for any more.
  static constexpr std::chrono::seconds kMaxReplyAge{1};
  static constexpr std::size_t kMaxWaiting = 64;
  //! Writes a packet and advances wire_free_at_ by its wire time; false on an I/O error.
  bool send(const std::vector<std::uint8_t>& packet);

  SerialPort& port_;
  ReplyTiming timing_;
  std::unique_ptr<PacketHandler> packets_;  //!< the protocol's encoders and status parser
  BusTraffic traffic_;
  std::array<std::size_t, 256> late_replies_{};
  std::deque<Waiting> waiting_;  //!< instructions sent and not yet answered, oldest first
  std::uint64_t next_seq_ = 0;
  // Reused by every transaction, so that a cycle allocates (almost) nothing.
  std::vector<std::uint8_t> packet_;                       //!< the instruction being sent
  std::vector<std::uint64_t> seqs_;                        //!< exchange(): its instructions' sequence numbers
  std::vector<std::optional<StatusReply>> answers_;        //!< exchange(): the statuses matched so far
  std::vector<bool> wrong_length_;                         //!< exchange(): a status without the data asked for
  std::vector<Expected<StatusReply, BusFailure>> results_;  //!< exchange()'s results
  //! When the bytes written so far will have left the wire: write() returns as soon as the
  //! driver has them, so a reply's timeout starts here, not at the return of write().
  MonotonicClock::time_point wire_free_at_{};
};

}  // namespace scara::executor
