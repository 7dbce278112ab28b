#include "executor/bus.hpp"

#include <array>
#include <chrono>

namespace scara::executor {

std::string BusFailure::describe() const {
  const std::string servo = "servo " + std::to_string(id);
  switch (kind) {
    case Kind::timeout: return servo + " did not answer";
    case Kind::corrupt: return servo + " sent a corrupt reply";
    case Kind::io: return "serial port I/O error talking to " + servo;
  }
  return servo + ": unknown bus failure";
}

Expected<StatusReply, BusFailure> Bus::transact(std::uint8_t id, const std::vector<std::uint8_t>& packet,
                                                std::size_t reply_parameters) {
  // Protocol 1.0 replies carry no sequence number: a reply arriving after its timeout would be
  // taken for the next one of the same length. After a timeout, wait half a turnaround for it
  // and throw it away before asking again.
  std::array<std::uint8_t, 256> buffer{};
  if (reply_may_be_late_) {
    const auto drain_until = MonotonicClock::now() + std::chrono::microseconds(timing_.turnaround_us / 2);
    while (port_.read_some(buffer, drain_until) > 0) {
    }
    reply_may_be_late_ = false;
  }
  port_.discard_input();
  parser_.clear();
  const std::size_t corrupt_before = parser_.corrupt_count();
  const std::size_t reply_bytes = kPacketOverhead + 1 + reply_parameters;
  const auto timeout = std::chrono::microseconds(static_cast<long>(reply_timeout_us(packet.size(), reply_bytes, timing_)));
  if (!port_.write_all(packet)) return Unexpected(BusFailure{BusFailure::Kind::io, id});
  traffic_.bytes_out += packet.size();
  const auto deadline = MonotonicClock::now() + timeout;
  bool any_bytes = false;
  for (;;) {
    const std::size_t n = port_.read_some(buffer, deadline);
    if (n == 0) break;
    any_bytes = true;
    traffic_.bytes_in += n;
    parser_.feed(std::span(buffer.data(), n));
    while (auto p = parser_.next()) {
      if (p->id != id || p->parameters.size() != reply_parameters) continue;  // stale or foreign
      return StatusReply{p->code, std::move(p->parameters)};
    }
  }
  reply_may_be_late_ = true;
  if (any_bytes || parser_.corrupt_count() != corrupt_before) return Unexpected(BusFailure{BusFailure::Kind::corrupt, id});
  return Unexpected(BusFailure{BusFailure::Kind::timeout, id});
}

Expected<StatusReply, BusFailure> Bus::ping(std::uint8_t id) { return transact(id, encode_ping(id), 0); }

Expected<StatusReply, BusFailure> Bus::read(std::uint8_t id, std::uint8_t address, std::uint8_t length) {
  return transact(id, encode_read(id, address, length), length);
}

Expected<StatusReply, BusFailure> Bus::write(std::uint8_t id, std::uint8_t address, std::span<const std::uint8_t> data,
                                             bool expect_reply) {
  const std::vector<std::uint8_t> packet = encode_write(id, address, data);
  if (expect_reply) return transact(id, packet, 0);
  if (!port_.write_all(packet)) return Unexpected(BusFailure{BusFailure::Kind::io, id});
  traffic_.bytes_out += packet.size();
  return StatusReply{};
}

bool Bus::sync_write(std::uint8_t address, std::uint8_t data_length, std::span<const SyncWriteEntry> entries) {
  const std::vector<std::uint8_t> packet = encode_sync_write(address, data_length, entries);
  if (!port_.write_all(packet)) return false;
  traffic_.bytes_out += packet.size();
  return true;
}

}  // namespace scara::executor
