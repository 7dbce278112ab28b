#include "executor/sim/protocol2_servo.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace scara::executor {
namespace {

using protocol2::ErrorNumber;
using Instruction2 = protocol2::Instruction;

constexpr std::uint8_t number(ErrorNumber e) { return static_cast<std::uint8_t>(e); }
// Present Load while moving freely, 0.1 % units: about 10 % (an estimate, as for 1.0).
constexpr std::int64_t kFreeMotionLoad = 100;
constexpr std::int64_t kBlockedLoad = 1000;
// Goal Position range in Extended Position Control mode.
constexpr std::int64_t kExtendedGoalLimit = 1048575;
constexpr std::uint8_t kResetAll = 0xFF;
constexpr std::uint8_t kResetAllButId = 0x01;

}  // namespace

Protocol2SimServo::Protocol2SimServo(const SimServoSpec& spec) : SimServoBase(spec) {
  load_factory_table(false, false);
  if (spec_.factory_default) {  // ID 1, 57 600 bps, Position mode, the factory limits
    load_ram_power_on();
    return;
  }
  memory_[reg2::kId] = spec_.id;
  memory_[reg2::kReturnDelayTime] = spec_.return_delay;
  if (spec_.baud_register) memory_[reg2::kBaudRate] = *spec_.baud_register;
  memory_[reg2::kOperatingMode] =
      spec_.operating_mode.value_or(spec_.multi_turn ? reg2::kExtendedPositionMode : reg2::kPositionMode);
  memory_[reg2::kDriveMode] = spec_.drive_mode;
  if (spec_.velocity_limit) set_value(reg2::kVelocityLimit, 4, *spec_.velocity_limit);
  set_value(reg2::kHomingOffset, 4, spec_.multi_turn_offset);
  if (spec_.angle_limits) {
    set_value(reg2::kMinPositionLimit, 4, (*spec_.angle_limits)[0]);
    set_value(reg2::kMaxPositionLimit, 4, (*spec_.angle_limits)[1]);
  }
  // The shaft starts where Present Position reads initial_position_tick.
  position_tick_ = goal_tick_ = spec_.initial_position_tick - spec_.multi_turn_offset;
  load_ram_power_on();
}

std::int64_t Protocol2SimServo::value(std::uint16_t address, std::uint8_t size, const std::array<std::uint8_t, kMemoryBytes>& m) const {
  const std::uint32_t raw = unsigned_le(m, address, size);
  if (size == 4) return static_cast<std::int32_t>(raw);
  if (size == 2) return static_cast<std::int16_t>(raw);
  return raw;
}

void Protocol2SimServo::set_value(std::uint16_t address, std::uint8_t size, std::int64_t v) {
  store_le(std::span(memory_).subspan(address), static_cast<std::uint32_t>(v), size);
}

void Protocol2SimServo::load_factory_table(bool keep_id, bool keep_baud) {
  const std::uint8_t id = memory_[reg2::kId];
  const std::uint8_t baud = memory_[reg2::kBaudRate];
  memory_.fill(0);
  writable_.fill(false);
  defined_.fill(false);
  item_start_.fill(false);
  for (const RegisterInfo& r : control_table(*spec_.model)) {
    item_start_[r.address] = true;
    for (int i = 0; i < r.size; ++i) {
      defined_[r.address + i] = true;
      writable_[r.address + i] = r.writable;
    }
    set_value(r.address, r.size, r.factory_default);
  }
  if (spec_.model_number) set_value(reg2::kModelNumber, 2, *spec_.model_number);
  if (keep_id) memory_[reg2::kId] = id;
  if (keep_baud) memory_[reg2::kBaudRate] = baud;
}

void Protocol2SimServo::load_ram_power_on() {
  for (const RegisterInfo& r : control_table(*spec_.model))
    if (r.address >= reg2::kEepromEnd) set_value(r.address, r.size, r.factory_default);
  set_value(reg2::kPresentInputVoltage, 2, spec_.voltage_dv);
  memory_[reg2::kPresentTemperature] = spec_.temperature_c;
  registered_.clear();
  goal_tick_ = std::round(position_tick_);
  set_value(reg2::kGoalPosition, 4, std::llround(goal_tick_) + value(reg2::kHomingOffset, 4, memory_));
  advance(last_t_s_);
}

void Protocol2SimServo::reboot() {
  memory_[reg2::kHardwareErrorStatus] = 0;
  load_ram_power_on();
}

std::vector<std::uint8_t> Protocol2SimServo::ping_data() const {
  return {memory_[reg2::kModelNumber], memory_[reg2::kModelNumber + 1], memory_[reg2::kFirmwareVersion]};
}

void Protocol2SimServo::factory_reset(std::uint8_t option) {
  load_factory_table(option != kResetAll, option != kResetAll && option != kResetAllButId);
  load_ram_power_on();
}

int Protocol2SimServo::baud_rate_bps() const { return executor::baud_rate_bps(memory_[reg2::kBaudRate], *spec_.model); }

bool Protocol2SimServo::answers(Instruction2 code) const {
  if (code == Instruction2::ping) return true;
  if (code == Instruction2::read || code == Instruction2::sync_read || code == Instruction2::bulk_read)
    return status_return_level() >= 1;
  return status_return_level() >= 2;
}

std::uint8_t Protocol2SimServo::status_alert() const {
  return memory_[reg2::kHardwareErrorStatus] != 0 ? protocol2::kAlertBit : 0;
}

void Protocol2SimServo::raise_hardware_error(std::uint8_t bit) {
  memory_[reg2::kHardwareErrorStatus] |= bit;
  if (memory_[reg2::kShutdown] & bit) memory_[reg2::kTorqueEnable] = 0;  // only a reboot turns it on again
}

void Protocol2SimServo::advance(double t_s) {
  const SimFaults& f = spec_.faults;
  if (f.overload_at_s && t_s >= *f.overload_at_s && !(memory_[reg2::kHardwareErrorStatus] & reg2::kHardwareOverload))
    raise_hardware_error(reg2::kHardwareOverload);
  if (f.overheat_at_s && t_s >= *f.overheat_at_s && !(memory_[reg2::kHardwareErrorStatus] & reg2::kHardwareOverheating)) {
    memory_[reg2::kPresentTemperature] = static_cast<std::uint8_t>(memory_[reg2::kTemperatureLimit] + 5);
    raise_hardware_error(reg2::kHardwareOverheating);
  }
  const std::int64_t volts = value(reg2::kPresentInputVoltage, 2, memory_);
  if (volts < value(reg2::kMinVoltageLimit, 2, memory_) || volts > value(reg2::kMaxVoltageLimit, 2, memory_))
    raise_hardware_error(reg2::kHardwareInputVoltage);
  if (memory_[reg2::kPresentTemperature] > memory_[reg2::kTemperatureLimit]) raise_hardware_error(reg2::kHardwareOverheating);

  const double dt_s = std::max(0.0, t_s - last_t_s_);
  last_t_s_ = std::max(last_t_s_, t_s);
  const bool stuck = f.stuck_at_s && t_s >= *f.stuck_at_s;
  const robot::ServoModel& m = *spec_.model;
  double rpm = 0;
  if (torque_enabled()) {
    const std::int64_t units = value(reg2::kProfileVelocity, 4, memory_);
    rpm = std::min(units == 0 ? m.no_load_speed_rpm : static_cast<double>(units) * m.moving_speed_unit_rpm, m.no_load_speed_rpm);
    if (!stuck) {
      const double step = rpm / 60.0 * m.ticks_per_range * dt_s;
      position_tick_ += std::clamp(goal_tick_ - position_tick_, -step, step);
    }
  }
  set_value(reg2::kPresentPosition, 4, std::llround(position_tick_) + value(reg2::kHomingOffset, 4, memory_));
  const bool moving = torque_enabled() && std::abs(goal_tick_ - position_tick_) > 0.5;
  memory_[reg2::kMoving] = moving ? 1 : 0;
  const int direction = goal_tick_ < position_tick_ ? -1 : 1;
  const bool turning = moving && !stuck;
  set_value(reg2::kPresentVelocity, 4, turning ? direction * std::llround(rpm / m.moving_speed_unit_rpm) : 0);
  set_value(reg2::kPresentLoad, 2, moving ? direction * (stuck ? kBlockedLoad : kFreeMotionLoad) : 0);
}

std::uint8_t Protocol2SimServo::read(std::uint16_t address, std::uint16_t length, std::vector<std::uint8_t>& out) const {
  if (length == 0 || address + length > kMemoryBytes) return number(ErrorNumber::access);
  out.assign(memory_.begin() + address, memory_.begin() + address + length);
  return 0;
}

std::uint8_t Protocol2SimServo::write(std::uint16_t address, std::span<const std::uint8_t> data) {
  if (data.empty() || address + data.size() > kMemoryBytes) return number(ErrorNumber::access);
  const std::size_t end = address + data.size();
  for (std::size_t a = address; a < end; ++a) {
    if (!defined_[a] || !writable_[a]) return number(ErrorNumber::access);
    if (a < reg2::kEepromEnd && torque_enabled()) return number(ErrorNumber::access);  // EEPROM locked while torque is on
  }
  // Whole items only: a write that starts or ends inside an item is a data length error.
  if (!item_start_[address] || (end < kMemoryBytes && defined_[end] && !item_start_[end])) return number(ErrorNumber::data_length);
  if (spec_.faults.eeprom_writes_lost && address < reg2::kEepromEnd) return 0;  // answered, not kept
  std::array<std::uint8_t, kMemoryBytes> next = memory_;
  std::copy(data.begin(), data.end(), next.begin() + address);
  for (const RegisterInfo& r : control_table(*spec_.model)) {
    if (r.address >= end || r.address + r.size <= address) continue;
    const std::int64_t v = value(r.address, r.size, next);
    if (r.address == reg2::kGoalPosition) {
      if (extended() ? std::abs(v) > kExtendedGoalLimit : v < 0 || v > 4095) return number(ErrorNumber::data_range);
      if (!extended() && (v < value(reg2::kMinPositionLimit, 4, next) || v > value(reg2::kMaxPositionLimit, 4, next)))
        return number(ErrorNumber::data_limit);
      continue;
    }
    if (v < r.min || v > r.max) return number(ErrorNumber::data_range);
  }
  if (end > reg2::kTorqueEnable && address <= reg2::kTorqueEnable && next[reg2::kTorqueEnable] && memory_[reg2::kHardwareErrorStatus] &&
      (memory_[reg2::kShutdown] & memory_[reg2::kHardwareErrorStatus]))
    return number(ErrorNumber::result_fail);  // after a shutdown only a reboot enables torque
  memory_ = next;
  if (address <= reg2::kGoalPosition && end >= reg2::kGoalPosition + 4u)
    goal_tick_ = static_cast<double>(value(reg2::kGoalPosition, 4, memory_) - value(reg2::kHomingOffset, 4, memory_));
  return 0;
}

void Protocol2SimServo::register_write(std::span<const std::uint8_t> parameters) {
  registered_.assign(parameters.begin(), parameters.end());
  memory_[reg2::kRegisteredInstruction] = 1;
}

bool Protocol2SimServo::action() {
  if (registered_.size() < 3) return false;
  const std::vector<std::uint8_t> p = std::exchange(registered_, {});
  memory_[reg2::kRegisteredInstruction] = 0;
  write(make_word(p[0], p[1]), std::span(p).subspan(2));
  return true;
}

Protocol2SimServo* Protocol2SimChain::servo(std::uint8_t id) {
  if (alone_ && alone_->id() == id) return alone_;
  for (Protocol2SimServo& s : servos_)
    if (s.id() == id) return &s;
  return nullptr;
}

std::optional<SimReply> Protocol2SimChain::status(Protocol2SimServo& servo, std::uint8_t error, std::vector<std::uint8_t> data, double t_s) {
  const SimFaults& f = servo.spec().faults;
  if (drops_reply(f, t_s, random_)) return std::nullopt;
  std::vector<std::uint8_t> bytes = protocol2::encode_status(servo.id(), static_cast<std::uint8_t>(servo.status_alert() | error), data);
  corrupt_reply(bytes, 4, f, t_s, random_);  // never the FF FF FD 00 header
  return SimReply{servo.id(), std::move(bytes), servo.return_delay_us()};
}

std::vector<SimReply> Protocol2SimChain::answer_bad_crc(const protocol2::Packet& garbled, double t_s, std::optional<int> line_bps) {
  for (Protocol2SimServo& s : servos_) s.advance(t_s);
  Protocol2SimServo* s = garbled.id == protocol2::kBroadcastId ? nullptr : servo(garbled.id);
  if (!s || !listening(*s, t_s, line_bps) || !s->answers(static_cast<Instruction2>(garbled.instruction))) return {};
  std::vector<SimReply> replies;
  if (auto r = status(*s, number(ErrorNumber::crc), {}, t_s)) replies.push_back(std::move(*r));
  return replies;
}

std::vector<SimReply> Protocol2SimChain::execute(const protocol2::Packet& instruction, double t_s, std::optional<int> line_bps) {
  for (Protocol2SimServo& s : servos_) s.advance(t_s);
  std::vector<SimReply> replies;
  const std::vector<std::uint8_t>& p = instruction.parameters;
  const auto code = static_cast<Instruction2>(instruction.instruction);
  const auto word = [&p](std::size_t at) { return make_word(p[at], p[at + 1]); };

  if (instruction.id == protocol2::kBroadcastId) {
    // Listed servos answer in the listed order, each once the one before it has: one that
    // cannot answer (silent, missing) holds back the rest. An ID listed again is ignored.
    const auto answer_in_turn = [&](const std::vector<std::array<std::uint16_t, 3>>& list) {
      std::vector<std::uint8_t> seen;
      for (const auto& [id, address, length] : list) {
        if (std::find(seen.begin(), seen.end(), id) != seen.end()) continue;
        seen.push_back(static_cast<std::uint8_t>(id));
        Protocol2SimServo* s = servo(static_cast<std::uint8_t>(id));
        // A damaged broadcast is not answered (its ID cannot be trusted): it holds back the rest too.
        if (!s || !listening(*s, t_s, line_bps) || !s->answers(code) || s->take_garbled(t_s)) break;
        const SimFaults& f = s->spec().faults;
        if (f.rejects_from_s && t_s >= *f.rejects_from_s) {
          if (auto r = status(*s, number(ErrorNumber::instruction), {}, t_s)) replies.push_back(std::move(*r));
          continue;
        }
        std::vector<std::uint8_t> data;
        const std::uint8_t error = s->read(address, length, data);
        if (auto r = status(*s, error, error ? std::vector<std::uint8_t>{} : data, t_s)) replies.push_back(std::move(*r));
      }
    };
    if (code == Instruction2::sync_write && p.size() >= 4) {
      const std::size_t length = word(2);
      for (std::size_t at = 4; at + 1 + length <= p.size(); at += 1 + length) {
        Protocol2SimServo* s = servo(p[at]);
        if (s && listening(*s, t_s, line_bps)) s->write(word(0), std::span(p).subspan(at + 1, length));
      }
    } else if (code == Instruction2::sync_read && p.size() >= 4) {
      std::vector<std::array<std::uint16_t, 3>> list;
      for (std::size_t at = 4; at < p.size(); ++at) list.push_back({p[at], word(0), word(2)});
      answer_in_turn(list);
    } else if (code == Instruction2::bulk_read) {
      std::vector<std::array<std::uint16_t, 3>> list;
      for (std::size_t at = 0; at + 5 <= p.size(); at += 5) list.push_back({p[at], word(at + 1), word(at + 3)});
      answer_in_turn(list);
    } else if (code == Instruction2::ping) {
      // Every servo answers in ID order [P2: "according to their arranged order"]; servos that
      // share an ID answer in the same turn, so their statuses overlap.
      std::vector<Protocol2SimServo*> in_order;
      for (Protocol2SimServo& s : servos_)
        if (listening(s, t_s, line_bps)) in_order.push_back(&s);
      std::stable_sort(in_order.begin(), in_order.end(), [](const Protocol2SimServo* a, const Protocol2SimServo* b) { return a->id() < b->id(); });
      for (std::size_t i = 0; i < in_order.size(); ++i) {
        if (i > 0 && in_order[i - 1]->id() == in_order[i]->id()) continue;
        const std::uint8_t id = in_order[i]->id();
        const std::size_t sharing = static_cast<std::size_t>(std::count_if(in_order.begin(), in_order.end(), [&](const Protocol2SimServo* s) { return s->id() == id; }));
        if (sharing > 1) {
          for (SimReply& r : execute_colliding(protocol2::Packet{id, instruction.instruction, 0, {}}, t_s, line_bps)) replies.push_back(std::move(r));
        } else if (auto r = status(*in_order[i], 0, in_order[i]->ping_data(), t_s)) {
          replies.push_back(std::move(*r));
        }
      }
    } else if (code == Instruction2::write && p.size() >= 3) {
      for (Protocol2SimServo& s : servos_)
        if (listening(s, t_s, line_bps)) s.write(word(0), std::span(p).subspan(2));
    } else if (code == Instruction2::action) {
      for (Protocol2SimServo& s : servos_)
        if (listening(s, t_s, line_bps)) s.action();
    }
    return replies;
  }

  if (!alone_ && std::count_if(servos_.begin(), servos_.end(), [&](const Protocol2SimServo& x) {
        return x.id() == instruction.id && listening(x, t_s, line_bps);
      }) > 1)
    return execute_colliding(instruction, t_s, line_bps);
  // The one with the ID that hears the line (another may hold the ID at another rate).
  Protocol2SimServo* s = alone_;
  for (Protocol2SimServo& x : servos_)
    if (!s && x.id() == instruction.id && listening(x, t_s, line_bps)) s = &x;
  if (!s || !listening(*s, t_s, line_bps)) return replies;
  const SimFaults& f = s->spec().faults;
  if (s->take_garbled(t_s)) return answer_bad_crc(instruction, t_s, line_bps);
  std::uint8_t error = 0;
  std::vector<std::uint8_t> data;
  if (f.rejects_from_s && t_s >= *f.rejects_from_s) {
    error = number(ErrorNumber::instruction);
  } else {
    switch (code) {
      case Instruction2::ping:
        data = s->ping_data();
        break;
      case Instruction2::read:
        if (p.size() != 4) error = number(ErrorNumber::data_length);
        else error = s->read(word(0), word(2), data);
        if (error) data.clear();
        break;
      case Instruction2::write:
        if (f.write_error) error = *f.write_error;
        else error = p.size() >= 3 ? s->write(word(0), std::span(p).subspan(2)) : number(ErrorNumber::data_length);
        break;
      case Instruction2::reg_write:
        if (p.size() >= 3) s->register_write(p);
        else error = number(ErrorNumber::data_length);
        break;
      case Instruction2::action:
        if (!s->action()) error = number(ErrorNumber::instruction);
        break;
      case Instruction2::reboot:
        s->reboot();
        break;
      case Instruction2::factory_reset:
        s->factory_reset(p.empty() ? kResetAll : p[0]);
        break;
      default:
        error = number(ErrorNumber::instruction);
        break;
    }
  }
  const bool reads = code == Instruction2::read || code == Instruction2::ping;
  if (!s->answers(reads ? code : Instruction2::write)) return replies;
  if (auto r = status(*s, error, std::move(data), t_s)) replies.push_back(std::move(*r));
  return replies;
}

std::vector<SimReply> Protocol2SimChain::execute_colliding(const protocol2::Packet& instruction, double t_s, std::optional<int> line_bps) {
  // Each executes it as if alone; the statuses, sent at the same time, reach the host as one
  // damaged packet (a 0 bit wins the line, so the bytewise AND) whose CRC never matches, as the
  // Protocol 1.0 chain models it (protocol1_servo.hpp).
  std::vector<Protocol2SimServo*> sharing;
  for (Protocol2SimServo& x : servos_)
    if (x.id() == instruction.id && listening(x, t_s, line_bps)) sharing.push_back(&x);
  std::vector<std::uint8_t> collided;
  for (Protocol2SimServo* x : sharing) {
    alone_ = x;
    for (const SimReply& r : execute(instruction, t_s, line_bps)) {
      collided.resize(std::max(collided.size(), r.bytes.size()), 0xFF);
      for (std::size_t i = 0; i < r.bytes.size(); ++i) collided[i] &= r.bytes[i];
    }
  }
  alone_ = nullptr;
  if (collided.size() < protocol2::kStatusOverhead) return {};
  const std::uint16_t crc = static_cast<std::uint16_t>(~protocol2::crc16(std::span(collided).first(collided.size() - 2)));
  collided[collided.size() - 2] = static_cast<std::uint8_t>(crc & 0xFF);
  collided[collided.size() - 1] = static_cast<std::uint8_t>(crc >> 8);
  return {SimReply{instruction.id, std::move(collided), sharing.front()->return_delay_us()}};
}

}  // namespace scara::executor
