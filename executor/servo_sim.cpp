#include "executor/servo_sim.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "executor/control_table.hpp"

namespace scara::executor {

std::vector<SimServoSpec> sim_servos_for(const robot::RobotDescription& robot) {
  std::vector<SimServoSpec> servos;
  for (const robot::JointDescription& joint : robot.joints) {
    SimServoSpec spec;
    spec.id = static_cast<std::uint8_t>(joint.servo.id);
    spec.model = joint.servo.model;
    spec.multi_turn = joint.servo.mode == robot::ServoMode::multi_turn;
    spec.initial_position_tick = joint.servo.zero_tick;
    servos.push_back(spec);
  }
  return servos;
}

SimServo::SimServo(const SimServoSpec& spec)
    : spec_(spec), position_tick_(spec.initial_position_tick), goal_tick_(spec.initial_position_tick) {
  reset_to_factory();
}

void SimServo::reset_to_factory() {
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
  memory_[reg::kId] = spec_.id;
  memory_[reg::kReturnDelayTime] = spec_.return_delay;
  if (spec_.model_number) set_word(reg::kModelNumber, *spec_.model_number);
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
  memory_[reg::kPresentVoltage] = spec_.voltage_dv;
  memory_[reg::kPresentTemperature] = spec_.temperature_c;
  goal_tick_ = std::round(position_tick_);
  set_word(reg::kGoalPosition, static_cast<std::uint16_t>(static_cast<std::int16_t>(goal_tick_)));
  advance(last_t_s_);
}

std::uint16_t SimServo::word(std::uint8_t address) const { return make_word(memory_[address], memory_[address + 1]); }

void SimServo::set_word(std::uint8_t address, std::uint16_t value) {
  memory_[address] = low_byte(value);
  memory_[address + 1] = high_byte(value);
}

bool SimServo::multi_turn() const {
  return spec_.model->has_multi_turn && word(reg::kCwAngleLimit) == reg::kMultiTurnAngleLimit &&
         word(reg::kCcwAngleLimit) == reg::kMultiTurnAngleLimit;
}

double SimServo::divider() const { return std::max<std::uint8_t>(memory_[reg::kResolutionDivider], 1); }

std::int16_t SimServo::multi_turn_offset() const { return static_cast<std::int16_t>(word(reg::kMultiTurnOffset)); }

bool SimServo::silent_at(double t_s) const {
  return spec_.faults.absent || (spec_.faults.silent_after_s && t_s >= *spec_.faults.silent_after_s);
}

void SimServo::shutdown_on(std::uint8_t bit) {
  hardware_error_ |= bit;
  if (memory_[reg::kShutdown] & bit) set_word(reg::kTorqueLimit, 0);
}

void SimServo::advance(double t_s) {
  const SimFaults& f = spec_.faults;
  if (f.overload_at_s && t_s >= *f.overload_at_s && !(hardware_error_ & kErrorOverload)) shutdown_on(kErrorOverload);
  if (f.overheat_at_s && t_s >= *f.overheat_at_s && !(hardware_error_ & kErrorOverheating)) {
    memory_[reg::kPresentTemperature] = static_cast<std::uint8_t>(memory_[reg::kTemperatureLimit] + 5);
    shutdown_on(kErrorOverheating);
  }
  const double dt_s = std::max(0.0, t_s - last_t_s_);
  last_t_s_ = std::max(last_t_s_, t_s);
  const bool stuck = f.stuck_at_s && t_s >= *f.stuck_at_s;
  if (torque_enabled() && word(reg::kTorqueLimit) > 0 && !stuck) {
    const robot::ServoModel& m = *spec_.model;
    const std::uint16_t units = word(reg::kMovingSpeed) & 0x3FF;
    double rpm = units == 0 ? m.no_load_speed_rpm : units * m.moving_speed_unit_rpm;
    rpm = std::min(rpm, m.no_load_speed_rpm);
    const double ticks_per_rev = m.ticks_per_range * 360.0 / m.range_deg;
    const double step = rpm / 60.0 * ticks_per_rev * dt_s;
    const double error = goal_tick_ - position_tick_;
    position_tick_ += std::clamp(error, -step, step);
  }
  // In multi-turn mode an MX reports (shaft / Resolution Divider) + Multi Turn Offset.
  const long present = multi_turn() ? std::lround(position_tick_ / divider()) + multi_turn_offset() : std::lround(position_tick_);
  set_word(reg::kPresentPosition, static_cast<std::uint16_t>(static_cast<std::int16_t>(present)));
  memory_[reg::kMoving] = std::abs(goal_tick_ - position_tick_) > 0.5 ? 1 : 0;
}

bool SimServo::read(std::uint8_t address, std::uint8_t length, std::vector<std::uint8_t>& out) const {
  if (length == 0 || address + length > static_cast<int>(memory_.size())) return false;
  out.assign(memory_.begin() + address, memory_.begin() + address + length);
  return true;
}

void SimServo::apply_goal(std::uint16_t raw) {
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

std::uint8_t SimServo::write(std::uint8_t address, std::span<const std::uint8_t> data) {
  if (data.empty() || address + data.size() > memory_.size()) return kErrorRange;
  const bool locked = memory_[reg::kLock] != 0;
  for (std::size_t i = 0; i < data.size(); ++i) {
    const std::size_t a = address + i;
    if (!defined_[a] || !writable_[a] || (locked && a < reg::kEepromEnd)) return kErrorRange;
  }
  const std::size_t end = address + data.size();
  if (address <= reg::kGoalPosition && end >= reg::kGoalPosition + 2u) {
    const std::uint16_t raw = make_word(data[reg::kGoalPosition - address], data[reg::kGoalPosition + 1 - address]);
    const std::uint16_t max_joint = static_cast<std::uint16_t>(spec_.model->joint_max_tick);
    if (!multi_turn() && raw > max_joint) return kErrorRange;
  }
  std::copy(data.begin(), data.end(), memory_.begin() + address);
  if (address <= reg::kGoalPosition && end >= reg::kGoalPosition + 2u) apply_goal(word(reg::kGoalPosition));
  return 0;
}

bool SimServo::action() {
  if (registered_.size() < 2) return false;
  const std::vector<std::uint8_t> p = std::exchange(registered_, {});
  write(p[0], std::span(p).subspan(1));
  return true;
}

std::uint8_t SimServo::status_error() const {
  std::uint8_t error = hardware_error_ | angle_limit_error_;
  const std::uint8_t v = memory_[reg::kPresentVoltage];
  if (v < memory_[reg::kMinVoltageLimit] || v > memory_[reg::kMaxVoltageLimit]) error |= kErrorInputVoltage;
  if (memory_[reg::kPresentTemperature] > memory_[reg::kTemperatureLimit]) error |= kErrorOverheating;
  return error;
}

ServoChain::ServoChain(std::vector<SimServoSpec> servos, std::uint64_t seed) : random_(seed) {
  for (const SimServoSpec& s : servos) servos_.emplace_back(s);
}

SimServo* ServoChain::servo(std::uint8_t id) {
  for (SimServo& s : servos_)
    if (s.spec().id == id) return &s;
  return nullptr;
}

std::optional<SimReply> ServoChain::status(SimServo& servo, std::uint8_t extra_error, std::vector<std::uint8_t> data,
                                           double t_s, bool always) {
  if (servo.silent_at(t_s)) return std::nullopt;
  if (!always && servo.status_return_level() < 2) return std::nullopt;
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const SimFaults& f = servo.spec().faults;
  const bool rates_apply = t_s >= f.rates_from_s;
  if (rates_apply && f.drop_rate > 0 && uniform(random_) < f.drop_rate) return std::nullopt;
  std::vector<std::uint8_t> bytes =
      encode_packet({servo.spec().id, static_cast<std::uint8_t>(servo.status_error() | extra_error), std::move(data)});
  if (rates_apply && f.corrupt_rate > 0 && uniform(random_) < f.corrupt_rate) {
    std::uniform_int_distribution<std::size_t> pick(2, bytes.size() - 1);
    bytes[pick(random_)] ^= 0x5A;
  }
  return SimReply{servo.spec().id, std::move(bytes)};
}

std::vector<SimReply> ServoChain::execute(const Packet& instruction, double t_s) {
  for (SimServo& s : servos_) s.advance(t_s);
  std::vector<SimReply> replies;
  const std::vector<std::uint8_t>& p = instruction.parameters;
  const auto code = static_cast<Instruction>(instruction.code);

  if (instruction.id == kBroadcastId) {
    if (code == Instruction::sync_write && p.size() >= 2) {
      const std::size_t length = p[1];
      for (std::size_t at = 2; at + 1 + length <= p.size(); at += 1 + length) {
        SimServo* s = servo(p[at]);
        if (s && !s->silent_at(t_s)) s->write(p[0], std::span(p).subspan(at + 1, length));
      }
    } else if (code == Instruction::bulk_read && !p.empty()) {
      for (std::size_t at = 1; at + 3 <= p.size(); at += 3) {
        SimServo* s = servo(p[at + 1]);
        if (!s || s->spec().model->model_number != 29) continue;  // MX only
        std::vector<std::uint8_t> data;
        const bool ok = s->read(p[at + 2], p[at], data);
        if (auto r = status(*s, ok ? std::uint8_t{0} : std::uint8_t{kErrorRange}, ok ? data : std::vector<std::uint8_t>{}, t_s, true))
          replies.push_back(std::move(*r));
      }
    } else if (code == Instruction::write && p.size() >= 2) {
      for (SimServo& s : servos_)
        if (!s.silent_at(t_s)) s.write(p[0], std::span(p).subspan(1));
    } else if (code == Instruction::action) {
      for (SimServo& s : servos_)
        if (!s.silent_at(t_s)) s.action();
    }
    return replies;
  }

  SimServo* s = servo(instruction.id);
  if (!s || s->silent_at(t_s)) return replies;
  std::optional<SimReply> reply;
  switch (code) {
    case Instruction::ping:
      reply = status(*s, 0, {}, t_s, true);
      break;
    case Instruction::read: {
      std::vector<std::uint8_t> data;
      if (p.size() != 2) {
        reply = status(*s, kErrorInstruction, {}, t_s, true);
      } else if (!s->read(p[0], p[1], data)) {
        reply = status(*s, kErrorRange, {}, t_s, s->status_return_level() >= 1);
      } else if (s->status_return_level() >= 1) {
        reply = status(*s, 0, std::move(data), t_s, true);
      }
      break;
    }
    case Instruction::write: {
      const std::uint8_t e = p.size() >= 2 ? s->write(p[0], std::span(p).subspan(1)) : std::uint8_t{kErrorInstruction};
      reply = status(*s, e, {}, t_s, false);
      break;
    }
    case Instruction::reg_write:
      if (p.size() >= 2) s->register_write(p);
      reply = status(*s, p.size() >= 2 ? std::uint8_t{0} : std::uint8_t{kErrorInstruction}, {}, t_s, false);
      break;
    case Instruction::action:
      reply = status(*s, s->action() ? std::uint8_t{0} : std::uint8_t{kErrorInstruction}, {}, t_s, false);
      break;
    case Instruction::factory_reset:
      s->reset_to_factory();
      reply = status(*s, 0, {}, t_s, false);
      break;
    default:
      reply = status(*s, kErrorInstruction, {}, t_s, false);
      break;
  }
  if (reply) replies.push_back(std::move(*reply));
  return replies;
}

}  // namespace scara::executor
