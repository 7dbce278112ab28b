#include "executor/dynamixel/bus.hpp"

#include <array>
#include <algorithm>
#include <chrono>
#include <cmath>

#include "executor/dynamixel/protocol2.hpp"

namespace scara::executor {

std::string BusFailure::describe() const {
  const std::string servo = "servo " + std::to_string(id);
  switch (kind) {
    case Kind::timeout: return servo + " did not answer";
    case Kind::corrupt: return servo + " sent a corrupt reply";
    case Kind::io: return "serial port I/O error (" + port_error + ") talking to " + servo;
  }
  return servo + ": unknown bus failure";
}

std::string describe_status_error(robot::Protocol protocol, std::uint8_t error) {
  return protocol == robot::Protocol::v2 ? protocol2::describe_status_error(error) : describe_status_error(error);
}

bool instruction_damaged(robot::Protocol protocol, std::uint8_t error) {
  if (protocol == robot::Protocol::v2) return protocol2::error_number(error) == protocol2::ErrorNumber::crc;
  return (error & kErrorChecksum) != 0;
}

bool Bus::send(const std::vector<std::uint8_t>& packet) {
  const auto start = std::max(MonotonicClock::now(), wire_free_at_);
  if (!port_.write_all(packet)) return false;
  traffic_.bytes_out += packet.size();
  wire_free_at_ = start + std::chrono::microseconds(std::lround(wire_time_us(packet.size(), timing_.baud_rate)));
  return true;
}

std::optional<std::uint64_t> Bus::match(const Packet& status) {
  // The bus answers in order: a status from this servo answers its oldest instruction still
  // waiting, and every instruction before that one (to other servos) was not answered at all.
  const auto it = std::find_if(waiting_.begin(), waiting_.end(), [&](const Waiting& w) { return w.id == status.id; });
  if (it == waiting_.end()) return std::nullopt;  // nothing of ours: a foreign or very old packet
  const std::uint64_t seq = it->seq;
  waiting_.erase(waiting_.begin(), std::next(it));
  return seq;
}

void Bus::expect_reply(std::uint8_t id, std::uint64_t seq) {
  const auto now = MonotonicClock::now();
  while (!waiting_.empty() && (now - waiting_.front().sent > kMaxReplyAge || waiting_.size() >= kMaxWaiting))
    waiting_.pop_front();  // never to be answered now; a reply that late is ignored
  waiting_.push_back({id, seq, now});
}

Expected<StatusReply, BusFailure> Bus::transact(std::uint8_t id, const std::vector<std::uint8_t>& packet,
                                                std::size_t reply_parameters, bool error_without_data) {
  const std::array<std::uint8_t, 1> ids{id};
  return std::move(exchange(packet, ids, reply_parameters, error_without_data).front());
}

std::span<Expected<StatusReply, BusFailure>> Bus::exchange(const std::vector<std::uint8_t>& packet,
                                                             std::span<const std::uint8_t> ids, std::size_t reply_parameters,
                                                             bool error_without_data) {
  // Replies carry no sequence number (1.0) or none we could use; the bus's order stands in for
  // one. Every instruction that expects a status waits in waiting_ (a SYNC_READ once per listed
  // servo); each status that arrives is matched to the oldest waiting instruction of its servo
  // (match()). A reply after its timeout is thus counted as that instruction's late reply, never
  // taken for a newer instruction's answer.
  std::vector<Expected<StatusReply, BusFailure>>& results = results_;
  results.clear();
  const auto fail_all = [&](BusFailure::Kind kind) {
    results.clear();
    for (std::uint8_t id : ids) results.push_back(Unexpected(BusFailure{kind, id, kind == BusFailure::Kind::io ? port_.last_error() : ""}));
    return std::span(results);
  };
  std::array<std::uint8_t, kReadChunkBytes> buffer{};
  if (!take_late_replies(buffer)) return fail_all(BusFailure::Kind::io);
  const std::size_t corrupt_before = packets_->damage_count();
  if (!send(packet)) return fail_all(BusFailure::Kind::io);
  std::vector<std::uint64_t>& seqs = seqs_;
  seqs.clear();
  for (std::uint8_t id : ids) {
    seqs.push_back(next_seq_++);
    expect_reply(id, seqs.back());
  }
  // The instruction leaves the wire at wire_free_at_ (after whatever was still queued, e.g. this
  // cycle's SYNC_WRITE), or later if this thread was preempted inside write(); then each servo's
  // return delay and reply, and the turnaround allowance.
  const double replies_us =
      static_cast<double>(ids.size()) * (wire_time_us(packets_->status_bytes(reply_parameters), timing_.baud_rate) + timing_.return_delay_us);
  const auto turnaround = std::chrono::microseconds(timing_.turnaround_us);
  auto deadline = std::max(wire_free_at_, MonotonicClock::now()) + turnaround +
                  std::chrono::microseconds(std::lround(replies_us));
  std::vector<std::optional<StatusReply>>& answers = answers_;
  answers.assign(ids.size(), std::nullopt);
  std::vector<bool>& wrong_length = wrong_length_;
  wrong_length.assign(ids.size(), false);
  bool extended = false;
  std::size_t settled = 0;
  while (settled < ids.size()) {
    const auto n = port_.read_some(buffer, deadline);
    if (!n) return fail_all(BusFailure::Kind::io);
    if (*n == 0) {
      // Woken long past the deadline: this thread was stalled, and the reply may be only now on
      // its way through the kernel. One more turnaround, so our own stall is not the servo's fault.
      const auto now = MonotonicClock::now();
      if (extended || now - deadline < turnaround / 2) break;
      extended = true;
      deadline = now + turnaround;
      continue;
    }
    traffic_.bytes_in += *n;
    packets_->feed(std::span(buffer.data(), *n));
    while (auto p = packets_->next_status()) {
      const std::optional<std::uint64_t> answers_seq = match(*p);
      const auto it = answers_seq ? std::find(seqs.begin(), seqs.end(), *answers_seq) : seqs.end();
      if (it == seqs.end()) {
        if (answers_seq) ++late_replies_[p->id];
        continue;
      }
      const auto i = static_cast<std::size_t>(it - seqs.begin());
      if (answers[i] || wrong_length[i]) continue;
      ++settled;
      if (p->parameters.size() == reply_parameters || (error_without_data && p->code != 0 && p->parameters.empty()))
        answers[i] = StatusReply{p->code, std::move(p->parameters)};
      else
        wrong_length[i] = true;  // e.g. a Checksum Error status without data: our instruction was damaged
    }
    if (MonotonicClock::now() >= deadline) break;  // a babbling device must not keep us here
  }
  // A servo that did not answer holds back those listed after it: they answer only after it, if
  // at all. Its entry waits for a late reply; theirs are forgotten, or a later READ's answer
  // would be taken for their late one (a late reply of theirs then has no entry of its own).
  bool held_back = false;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (answers[i] || wrong_length[i]) continue;
    if (held_back) std::erase_if(waiting_, [&](const Waiting& w) { return w.seq == seqs[i]; });
    held_back = true;
  }
  const bool damaged = packets_->damage_count() != corrupt_before;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (answers[i]) results.push_back(std::move(*answers[i]));
    else if (wrong_length[i] || damaged) results.push_back(Unexpected(BusFailure{BusFailure::Kind::corrupt, ids[i], {}}));
    else results.push_back(Unexpected(BusFailure{BusFailure::Kind::timeout, ids[i], {}}));
  }
  return results;
}

bool Bus::take_late_replies(std::span<std::uint8_t> buffer) {
  for (int chunk = 0; chunk < kMaxLateChunks; ++chunk) {  // what is pending now; a babbling bus cannot keep us here
    const auto n = port_.read_some(buffer, MonotonicClock::now());
    if (!n) return false;
    if (*n == 0) break;
    traffic_.bytes_in += *n;
    packets_->feed(buffer.first(*n));
  }
  while (auto p = packets_->next_status())  // a partial packet stays: its rest comes first (the bus is in order)
    if (match(*p)) ++late_replies_[p->id];
  return true;
}

Expected<StatusReply, BusFailure> Bus::ping(std::uint8_t id) {
  packets_->encode_ping(packet_, id);
  const std::size_t data = packets_->ping_data_bytes();
  return transact(id, packet_, data, data > 0);  // a failed 2.0 PING carries no model number
}

Expected<StatusReply, BusFailure> Bus::read(std::uint8_t id, std::uint16_t address, std::uint16_t length) {
  packets_->encode_read(packet_, id, address, length);
  return transact(id, packet_, length);
}

Expected<StatusReply, BusFailure> Bus::write(std::uint8_t id, std::uint16_t address, std::span<const std::uint8_t> data,
                                             bool expect_reply) {
  packets_->encode_write(packet_, id, address, data);
  if (expect_reply) return transact(id, packet_, 0);
  if (!send(packet_)) return Unexpected(BusFailure{BusFailure::Kind::io, id, port_.last_error()});
  return StatusReply{};
}

bool Bus::sync_write(std::uint16_t address, std::uint16_t data_length, std::span<const SyncWriteEntry> entries) {
  packets_->encode_sync_write(packet_, address, data_length, entries);
  return send(packet_);
}

std::span<Expected<StatusReply, BusFailure>> Bus::sync_read(std::uint16_t address, std::uint16_t length,
                                                            std::span<const std::uint8_t> ids) {
  packets_->encode_sync_read(packet_, address, length, ids);
  return exchange(packet_, ids, length);
}

}  // namespace scara::executor
