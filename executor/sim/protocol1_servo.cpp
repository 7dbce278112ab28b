#include "executor/sim/protocol1_servo.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "executor/dynamixel/control_table.hpp"
#include "robot/servo_conversion.hpp"

namespace scara::executor {

namespace {

// Present Load while moving freely: the gear train's friction, about 10 % of full torque
// (an estimate; the simulated arm carries no load model).
constexpr std::uint16_t kFreeMotionLoad = 102;
// Bit 10 of Present Speed and Present Load: the CW direction (toward lower ticks).
constexpr std::uint16_t kCwDirectionBit = 0x400;
// Goal Position range in multi-turn mode (signed).
constexpr std::int32_t kMultiTurnGoalLimit = 28672;

bool answers_bulk_read(const robot::ServoModel& model) { return model.model_number == robot::model_number::kMx28; }  // MX only

}  // namespace

Protocol1SimServo::Protocol1SimServo(const SimServoSpec& spec) : SimServoBase(spec) {
  load_factory_table();
  if (spec_.factory_default) {
    load_ram_power_on();
    return;
  }
  // The EEPROM as configured for this chain.
  memory_[reg::kId] = spec_.id;
  memory_[reg::kReturnDelayTime] = spec_.return_delay;
  if (spec_.baud_register) memory_[reg::kBaudRate] = *spec_.baud_register;
  if (spec_.angle_limits) {
    set_word(reg::kCwAngleLimit, (*spec_.angle_limits)[0]);
    set_word(reg::kCcwAngleLimit, (*spec_.angle_limits)[1]);
  } else if (spec_.multi_turn) {
    set_word(reg::kCwAngleLimit, reg::kMultiTurnAngleLimit);
    set_word(reg::kCcwAngleLimit, reg::kMultiTurnAngleLimit);
  }
  if (spec_.model->has_multi_turn) {
    set_word(reg::kMultiTurnOffset, static_cast<std::uint16_t>(spec_.multi_turn_offset));
    memory_[reg::kResolutionDivider] = spec_.resolution_divider;
  }
  load_ram_power_on();
}

void Protocol1SimServo::load_factory_table() {
  memory_.fill(0);
  writable_.fill(false);
  defined_.fill(false);
  for (const RegisterInfo& r : control_table(*spec_.model)) {
    for (int i = 0; i < r.size; ++i) {
      defined_[r.address + i] = true;
      writable_[r.address + i] = r.writable;
    }
    if (r.size == 2) set_word(r.address, r.factory_default);
    else memory_[r.address] = static_cast<std::uint8_t>(r.factory_default);
  }
  if (spec_.model_number) set_word(reg::kModelNumber, *spec_.model_number);
}

void Protocol1SimServo::load_ram_power_on() {
  for (const RegisterInfo& r : control_table(*spec_.model)) {
    if (r.address < reg::kEepromEnd) continue;
    if (r.size == 2) set_word(r.address, r.factory_default);
    else memory_[r.address] = static_cast<std::uint8_t>(r.factory_default);
  }
  set_word(reg::kTorqueLimit, word(reg::kMaxTorque));
  memory_[reg::kPresentVoltage] = spec_.voltage_dv;
  memory_[reg::kPresentTemperature] = spec_.temperature_c;
  registered_.clear();
  hardware_error_ = 0;
  angle_limit_error_ = 0;
  goal_tick_ = std::round(position_tick_);
  const long goal = multi_turn() ? std::lround(goal_tick_ / divider()) + multi_turn_offset() : std::lround(goal_tick_);
  set_word(reg::kGoalPosition, static_cast<std::uint16_t>(static_cast<std::int16_t>(goal)));
  advance(last_t_s_);
}

void Protocol1SimServo::factory_reset() {
  load_factory_table();
  load_ram_power_on();
}

void Protocol1SimServo::power_cycle() {
  std::array<std::uint8_t, reg::kEepromEnd> eeprom{};
  std::copy_n(memory_.begin(), eeprom.size(), eeprom.begin());
  load_factory_table();
  std::copy(eeprom.begin(), eeprom.end(), memory_.begin());
  load_ram_power_on();
}

int Protocol1SimServo::baud_rate_bps() const { return executor::baud_rate_bps(memory_[reg::kBaudRate], *spec_.model); }

bool Protocol1SimServo::answers(Instruction code) const {
  if (code == Instruction::ping) return true;
  if (code == Instruction::read) return status_return_level() >= 1;
  return status_return_level() >= 2;
}

std::uint16_t Protocol1SimServo::word(std::uint8_t address) const { return make_word(memory_[address], memory_[address + 1]); }

void Protocol1SimServo::set_word(std::uint8_t address, std::uint16_t value) {
  memory_[address] = low_byte(value);
  memory_[address + 1] = high_byte(value);
}

bool Protocol1SimServo::multi_turn() const {
  return spec_.model->has_multi_turn && word(reg::kCwAngleLimit) == reg::kMultiTurnAngleLimit &&
         word(reg::kCcwAngleLimit) == reg::kMultiTurnAngleLimit;
}

double Protocol1SimServo::divider() const { return std::max<std::uint8_t>(memory_[reg::kResolutionDivider], 1); }

std::int16_t Protocol1SimServo::multi_turn_offset() const { return static_cast<std::int16_t>(word(reg::kMultiTurnOffset)); }

void Protocol1SimServo::shutdown_on(std::uint8_t bit) {
  hardware_error_ |= bit;
  if (memory_[reg::kShutdown] & bit) set_word(reg::kTorqueLimit, 0);
}

void Protocol1SimServo::advance(double t_s) {
  const SimFaults& f = spec_.faults;
  if (f.overload_at_s && t_s >= *f.overload_at_s && !(hardware_error_ & kErrorOverload)) shutdown_on(kErrorOverload);
  if (f.overheat_at_s && t_s >= *f.overheat_at_s && !(hardware_error_ & kErrorOverheating)) {
    memory_[reg::kPresentTemperature] = static_cast<std::uint8_t>(memory_[reg::kTemperatureLimit] + 5);
    shutdown_on(kErrorOverheating);
  }
  const double dt_s = std::max(0.0, t_s - last_t_s_);
  last_t_s_ = std::max(last_t_s_, t_s);
  const bool stuck = f.stuck_at_s && t_s >= *f.stuck_at_s;
  const bool driving = torque_enabled() && word(reg::kTorqueLimit) > 0;
  double rpm = 0;
  if (driving) {
    const robot::ServoModel& m = *spec_.model;
    const std::uint16_t units = word(reg::kMovingSpeed) & 0x3FF;
    rpm = std::min(units == 0 ? m.no_load_speed_rpm : units * m.moving_speed_unit_rpm, m.no_load_speed_rpm);
    if (!stuck) {
      const double ticks_per_rev = m.ticks_per_range * 360.0 / m.range_deg;
      const double step = rpm / 60.0 * ticks_per_rev * dt_s;
      position_tick_ += std::clamp(goal_tick_ - position_tick_, -step, step);
    }
  }
  // In multi-turn mode an MX reports (shaft / Resolution Divider) + Multi Turn Offset.
  const long present = multi_turn() ? std::lround(position_tick_ / divider()) + multi_turn_offset() : std::lround(position_tick_);
  set_word(reg::kPresentPosition, static_cast<std::uint16_t>(static_cast<std::int16_t>(present)));
  const bool moving = std::abs(goal_tick_ - position_tick_) > 0.5;
  memory_[reg::kMoving] = moving ? 1 : 0;
  update_speed_and_load(driving ? rpm : 0.0, driving && moving, stuck);
}

void Protocol1SimServo::update_speed_and_load(double rpm, bool moving, bool stuck) {
  const std::uint16_t direction = goal_tick_ < position_tick_ ? kCwDirectionBit : 0;
  std::uint16_t speed = 0;
  std::uint16_t load = 0;
  if (moving && !stuck) {
    speed = static_cast<std::uint16_t>(std::min(1023L, std::lround(rpm / spec_.model->moving_speed_unit_rpm)));
    load = kFreeMotionLoad;
  } else if (moving) {
    load = std::min<std::uint16_t>(word(reg::kTorqueLimit), 1023);  // blocked: pushing at its torque limit
  }
  set_word(reg::kPresentSpeed, speed == 0 ? 0 : static_cast<std::uint16_t>(speed | direction));
  set_word(reg::kPresentLoad, load == 0 ? 0 : static_cast<std::uint16_t>(load | direction));
}

bool Protocol1SimServo::read(std::uint8_t address, std::uint8_t length, std::vector<std::uint8_t>& out) const {
  if (length == 0 || address + length > static_cast<int>(memory_.size())) return false;
  out.assign(memory_.begin() + address, memory_.begin() + address + length);
  return true;
}

void Protocol1SimServo::apply_goal(std::uint16_t raw) {
  if (multi_turn()) {
    goal_tick_ = (static_cast<std::int16_t>(raw) - multi_turn_offset()) * divider();
    angle_limit_error_ = 0;
    return;
  }
  const std::uint16_t cw = word(reg::kCwAngleLimit);
  const std::uint16_t ccw = word(reg::kCcwAngleLimit);
  if (cw == 0 && ccw == 0) return;  // wheel mode: no position control
  if (raw < cw || raw > ccw) {
    angle_limit_error_ = kErrorAngleLimit;
    return;
  }
  angle_limit_error_ = 0;
  goal_tick_ = raw;
}

bool Protocol1SimServo::in_range(const RegisterInfo& r, const std::array<std::uint8_t, 80>& m) const {
  const std::uint16_t raw = r.size == 2 ? make_word(m[r.address], m[r.address + 1]) : m[r.address];
  std::int32_t value = r.min < 0 ? static_cast<std::int16_t>(raw) : raw;
  std::int32_t min = r.min;
  std::int32_t max = r.max;
  if (r.address == reg::kGoalPosition && multi_turn()) {
    value = static_cast<std::int16_t>(raw);
    min = -kMultiTurnGoalLimit;
    max = kMultiTurnGoalLimit;
  }
  if (r.address == reg::kMovingSpeed && word(reg::kCwAngleLimit) == 0 && word(reg::kCcwAngleLimit) == 0)
    max = 2047;  // wheel mode: bit 10 is the direction
  return value >= min && value <= max;
}

std::uint8_t Protocol1SimServo::write(std::uint8_t address, std::span<const std::uint8_t> data) {
  if (data.empty() || address + data.size() > memory_.size()) return kErrorRange;
  const bool locked = memory_[reg::kLock] != 0;
  for (std::size_t i = 0; i < data.size(); ++i) {
    const std::size_t a = address + i;
    if (!defined_[a] || !writable_[a] || (locked && a < reg::kEepromEnd)) return kErrorRange;
  }
  const std::size_t end = address + data.size();
  std::array<std::uint8_t, 80> next = memory_;
  std::copy(data.begin(), data.end(), next.begin() + address);
  // A value out of an item's range refuses the whole write; Lock stays 1 until a power cycle.
  for (const RegisterInfo& r : control_table(*spec_.model))
    if (r.address < end && r.address + r.size > address && !in_range(r, next)) return kErrorRange;
  if (locked && next[reg::kLock] == 0) return kErrorRange;
  if (spec_.faults.eeprom_writes_lost && address < reg::kEepromEnd) return 0;
  memory_ = next;
  if (address <= reg::kGoalPosition && end >= reg::kGoalPosition + 2u) apply_goal(word(reg::kGoalPosition));
  return 0;
}

void Protocol1SimServo::register_write(std::span<const std::uint8_t> parameters) {
  registered_.assign(parameters.begin(), parameters.end());
  memory_[reg::kRegistered] = 1;
}

bool Protocol1SimServo::action() {
  if (registered_.size() < 2) return false;
  const std::vector<std::uint8_t> p = std::exchange(registered_, {});
  memory_[reg::kRegistered] = 0;
  write(p[0], std::span(p).subspan(1));
  return true;
}

std::uint8_t Protocol1SimServo::status_error() const {
  std::uint8_t error = hardware_error_ | angle_limit_error_;
  const std::uint8_t v = memory_[reg::kPresentVoltage];
  if (v < memory_[reg::kMinVoltageLimit] || v > memory_[reg::kMaxVoltageLimit]) error |= kErrorInputVoltage;
  if (memory_[reg::kPresentTemperature] > memory_[reg::kTemperatureLimit]) error |= kErrorOverheating;
  return error;
}

Protocol1SimServo* Protocol1SimChain::servo(std::uint8_t id) {
  for (Protocol1SimServo& s : servos_)
    if (s.id() == id) return &s;
  return nullptr;
}

std::optional<SimReply> Protocol1SimChain::status(Protocol1SimServo& servo, std::uint8_t reply_id, std::uint8_t extra_error,
                                           std::vector<std::uint8_t> data, double t_s) {
  const SimFaults& f = servo.spec().faults;
  if (drops_reply(f, t_s, random_)) return std::nullopt;
  std::vector<std::uint8_t> bytes =
      encode_packet({reply_id, static_cast<std::uint8_t>(servo.status_error() | extra_error), std::move(data)});
  corrupt_reply(bytes, 2, f, t_s, random_);  // never the FF FF header
  return SimReply{reply_id, std::move(bytes), servo.return_delay_us()};
}

std::vector<SimReply> Protocol1SimChain::answer_bad_checksum(const Packet& garbled, double t_s, std::optional<int> line_bps) {
  for (Protocol1SimServo& s : servos_) s.advance(t_s);
  Protocol1SimServo* s = garbled.id == kBroadcastId ? nullptr : servo(garbled.id);
  if (!s || !listening(*s, t_s, line_bps) || !s->answers(static_cast<Instruction>(garbled.code))) return {};
  std::vector<SimReply> replies;
  if (auto r = status(*s, garbled.id, kErrorChecksum, {}, t_s)) replies.push_back(std::move(*r));
  return replies;
}

std::vector<SimReply> Protocol1SimChain::execute(const Packet& instruction, double t_s, std::optional<int> line_bps) {
  for (Protocol1SimServo& s : servos_) s.advance(t_s);
  std::vector<SimReply> replies;
  const std::vector<std::uint8_t>& p = instruction.parameters;
  const auto code = static_cast<Instruction>(instruction.code);

  if (instruction.id == kBroadcastId) {
    if (code == Instruction::sync_write && p.size() >= 2) {
      const std::size_t length = p[1];
      for (std::size_t at = 2; at + 1 + length <= p.size(); at += 1 + length) {
        Protocol1SimServo* s = servo(p[at]);
        if (s && listening(*s, t_s, line_bps)) s->write(p[0], std::span(p).subspan(at + 1, length));
      }
    } else if (code == Instruction::bulk_read && !p.empty()) {
      // Each listed MX answers once the status of the ID listed before it has passed on the bus:
      // a servo that does not answer (an AX-12A, a silent or missing one) stalls the rest. An ID
      // listed again is ignored.
      std::vector<std::uint8_t> seen;
      for (std::size_t at = 1; at + 3 <= p.size(); at += 3) {
        const std::uint8_t id = p[at + 1];
        if (std::find(seen.begin(), seen.end(), id) != seen.end()) continue;
        seen.push_back(id);
        Protocol1SimServo* s = servo(id);
        if (!s || !listening(*s, t_s, line_bps) || !answers_bulk_read(*s->spec().model)) break;
        std::vector<std::uint8_t> data;
        const bool ok = s->read(p[at + 2], p[at], data);
        if (auto r = status(*s, id, ok ? std::uint8_t{0} : std::uint8_t{kErrorRange}, ok ? data : std::vector<std::uint8_t>{}, t_s))
          replies.push_back(std::move(*r));
      }
    } else if (code == Instruction::write && p.size() >= 2) {
      for (Protocol1SimServo& s : servos_)
        if (listening(s, t_s, line_bps)) s.write(p[0], std::span(p).subspan(1));
    } else if (code == Instruction::action) {
      for (Protocol1SimServo& s : servos_)
        if (listening(s, t_s, line_bps)) s.action();
    }
    return replies;
  }

  std::vector<Protocol1SimServo*> addressed;
  for (Protocol1SimServo& s : servos_)
    if (s.id() == instruction.id && listening(s, t_s, line_bps)) addressed.push_back(&s);
  if (addressed.size() == 1) return execute_unicast(*addressed[0], instruction, t_s, line_bps);
  // Statuses sent at the same time overlap on the wire: the host receives one damaged packet
  // (a 0 bit wins the line, so the bytewise AND) whose checksum never matches.
  std::vector<std::uint8_t> collided;
  for (Protocol1SimServo* s : addressed)
    for (const SimReply& r : execute_unicast(*s, instruction, t_s, line_bps)) {
      collided.resize(std::max(collided.size(), r.bytes.size()), 0xFF);
      for (std::size_t i = 0; i < r.bytes.size(); ++i) collided[i] &= r.bytes[i];
    }
  if (collided.size() < kPacketOverhead + 1) return replies;
  collided.back() = static_cast<std::uint8_t>(~packet_checksum(std::span(collided).subspan(2, collided.size() - 3)));
  replies.push_back({instruction.id, std::move(collided), addressed[0]->return_delay_us()});
  return replies;
}

std::vector<SimReply> Protocol1SimChain::execute_unicast(Protocol1SimServo& servo, const Packet& instruction, double t_s,
                                                  std::optional<int> line_bps) {
  std::vector<SimReply> replies;
  Protocol1SimServo* s = &servo;
  const std::vector<std::uint8_t>& p = instruction.parameters;
  const auto code = static_cast<Instruction>(instruction.code);
  const SimFaults& f = s->spec().faults;
  if (s->take_garbled(t_s)) return answer_bad_checksum(instruction, t_s, line_bps);
  // The status goes out under the ID the instruction was addressed to, even when it wrote the ID.
  const std::uint8_t reply_id = instruction.id;
  std::uint8_t error = 0;
  std::vector<std::uint8_t> data;
  if (f.rejects_from_s && t_s >= *f.rejects_from_s) {
    error = kErrorInstruction;
  } else {
    switch (code) {
      case Instruction::ping:
        break;
      case Instruction::read:
        if (p.size() != 2) error = kErrorInstruction;
        else if (!s->read(p[0], p[1], data)) error = kErrorRange;
        break;
      case Instruction::write:
        if (f.write_error) error = *f.write_error;
        else error = p.size() >= 2 ? s->write(p[0], std::span(p).subspan(1)) : std::uint8_t{kErrorInstruction};
        break;
      case Instruction::reg_write:
        if (p.size() >= 2) s->register_write(p);
        else error = kErrorInstruction;
        break;
      case Instruction::action:
        if (!s->action()) error = kErrorInstruction;
        break;
      case Instruction::factory_reset:
        s->factory_reset();
        break;
      default:
        error = kErrorInstruction;
        break;
    }
  }
  // A malformed READ is answered like any READ would be; an unknown instruction as a WRITE.
  if (!s->answers(code == Instruction::read || code == Instruction::ping ? code : Instruction::write)) return replies;
  if (auto r = status(*s, reply_id, error, std::move(data), t_s)) replies.push_back(std::move(*r));
  return replies;
}

}  // namespace scara::executor
