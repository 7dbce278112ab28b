#include "executor/bus.hpp"

#include <array>
#include <algorithm>
#include <chrono>
#include <cmath>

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

bool Bus::send(const std::vector<std::uint8_t>& packet) {
  const auto start = std::max(MonotonicClock::now(), wire_free_at_);
  if (!port_.write_all(packet)) return false;
  traffic_.bytes_out += packet.size();
  wire_free_at_ = start + std::chrono::microseconds(std::lround(wire_time_us(packet.size(), timing_.baud_rate)));
  return true;
}

Expected<StatusReply, BusFailure> Bus::transact(std::uint8_t id, const std::vector<std::uint8_t>& packet,
                                                std::size_t reply_parameters) {
  // Protocol 1.0 replies carry no sequence number: a reply arriving after its timeout would be
  // taken for the next one with the same ID and length. After a timeout, input for half a
  // turnaround past that timeout is a late reply and thrown away (in streaming that time has
  // passed before the next cycle's READ, so it costs nothing); a reply later still is taken as lost.
  std::array<std::uint8_t, 256> buffer{};
  while (MonotonicClock::now() < late_reply_until_) {
    const auto n = port_.read_some(buffer, late_reply_until_);
    if (!n) return Unexpected(BusFailure{BusFailure::Kind::io, id});
    if (*n == 0) break;
  }
  port_.discard_input();
  parser_.clear();
  const std::size_t corrupt_before = parser_.corrupt_count();
  const std::size_t reply_bytes = kPacketOverhead + 1 + reply_parameters;
  if (!send(packet)) return Unexpected(BusFailure{BusFailure::Kind::io, id});
  // The instruction leaves the wire at wire_free_at_ (after whatever was still queued, e.g. this
  // cycle's SYNC_WRITE); then the servo's return delay, its reply, and the turnaround allowance.
  const auto deadline = wire_free_at_ + std::chrono::microseconds(std::lround(reply_timeout_us(0, reply_bytes, timing_)));
  bool any_bytes = false;
  for (;;) {
    const auto n = port_.read_some(buffer, deadline);
    if (!n) return Unexpected(BusFailure{BusFailure::Kind::io, id});
    if (*n == 0) break;
    any_bytes = true;
    traffic_.bytes_in += *n;
    parser_.feed(std::span(buffer.data(), *n));
    while (auto p = parser_.next()) {
      if (p->id != id || p->parameters.size() != reply_parameters) continue;  // stale or foreign
      return StatusReply{p->code, std::move(p->parameters)};
    }
    if (MonotonicClock::now() >= deadline) break;  // a babbling device must not keep us here
  }
  late_reply_until_ = deadline + std::chrono::microseconds(timing_.turnaround_us / 2);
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
  if (!send(packet)) return Unexpected(BusFailure{BusFailure::Kind::io, id});
  return StatusReply{};
}

bool Bus::sync_write(std::uint8_t address, std::uint8_t data_length, std::span<const SyncWriteEntry> entries) {
  const std::vector<std::uint8_t> packet = encode_sync_write(address, data_length, entries);
  return send(packet);
}

}  // namespace scara::executor
