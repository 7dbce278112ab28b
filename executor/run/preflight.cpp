#include "executor/run/preflight.hpp"

#include <algorithm>
#include <functional>

#include "executor/dynamixel/control_table.hpp"
#include "executor/dynamixel/protocol2.hpp"
#include "base/number_text.hpp"
#include "robot/program_check.hpp"
#include "robot/servo_conversion.hpp"

namespace scara::executor {

std::string volts_text(int decivolts) { return scara::format_fixed(decivolts / kDecivoltsPerVolt, 1); }

namespace {

constexpr int kPreflightAttempts = 3;
constexpr int kPreflightTurnaroundUs = 20000;

}  // namespace

std::string servo_name(const robot::RobotDescription& robot, std::size_t k) {
  return "servo " + std::to_string(robot.joints[k].servo.id) + " (" + std::string(robot::kJointNames[k]) + ")";
}

std::int32_t decode_position(const robot::ServoConfig& servo, std::span<const std::uint8_t> data) {
  if (data.size() == 4)
    return int32_le(data);
  const std::uint16_t raw = make_word(data[0], data[1]);
  if (servo.mode == robot::ServoMode::multi_turn) return static_cast<std::int16_t>(raw);
  return raw;
}

namespace {
// The parameters before the per-servo part of a SYNC_WRITE or SYNC_READ: address and data
// length, a byte each in Protocol 1.0, two each in 2.0.
constexpr std::size_t kSyncHeadBytes1 = 2;
constexpr std::size_t kSyncHeadBytes2 = 4;
// A Protocol 1.0 READ's parameters: address and length.
constexpr std::size_t kReadParameterBytes1 = 2;
}  // namespace

std::size_t goal_sync_write_bytes(robot::Protocol protocol) {
  const std::size_t per_servo = 1 + motion_registers(protocol).goal_write_bytes;
  if (protocol == robot::Protocol::v2) return protocol2::kInstructionOverhead + kSyncHeadBytes2 + robot::kJointCount * per_servo;
  return kPacketOverhead + 1 + kSyncHeadBytes1 + robot::kJointCount * per_servo;
}

std::size_t cycle_read_bytes(robot::Protocol protocol) {
  const std::size_t position = motion_registers(protocol).position_bytes;
  if (protocol == robot::Protocol::v2)
    return protocol2::kInstructionOverhead + kSyncHeadBytes2 + robot::kJointCount +
           robot::kJointCount * (protocol2::kStatusOverhead + position);
  return (kPacketOverhead + 1 + kReadParameterBytes1) + (kPacketOverhead + 1 + position);
}

double cycle_worst_case_us(const ReplyTiming& timing, robot::Protocol protocol) {
  const double replies = protocol == robot::Protocol::v2 ? robot::kJointCount : 1;
  return wire_time_us(goal_sync_write_bytes(protocol) + cycle_read_bytes(protocol), timing.baud_rate) +
         replies * timing.return_delay_us + timing.turnaround_us;
}

bool is_rest_sample(const robot::SampledProgram& program, std::size_t i) {
  return i == 0 || program.samples[i].goal_tick == program.samples[i - 1].goal_tick;
}

std::optional<PreflightFailure> check_program_for_robot(const robot::RobotDescription& robot,
                                                        const formats::Program& program, std::size_t from_sample,
                                                        const ReplyTiming& timing) {
  if (program.header.robot_fingerprint != robot.fingerprint)
    return PreflightFailure{FailureKind::program_invalid, "the program was made for robot '" + program.header.robot_name +
                                                 "' (fingerprint " + program.header.robot_fingerprint.substr(0, 12) +
                                                 "...), not for '" + robot.name + "' (" + robot.fingerprint.substr(0, 12) + "...)"};
  if (auto v = robot::check_program(robot, program.body))
    return PreflightFailure{FailureKind::program_invalid, "program check failed: " + v->describe()};
  if (from_sample >= program.body.samples.size())
    return PreflightFailure{FailureKind::program_invalid, "--from-sample " + std::to_string(from_sample) + " is past the last sample " +
                                                 std::to_string(program.body.samples.size() - 1)};
  if (!is_rest_sample(program.body, from_sample)) {
    // The approach ends at rest; a sample in motion would follow it with a jump to full speed
    // that no check has seen. At a rest sample the junction is the program's own.
    std::string m = "--from-sample " + std::to_string(from_sample) + " is in motion (it differs from sample " +
                    std::to_string(from_sample - 1) + "); resume at a rest sample: ";
    std::size_t before = from_sample - 1;
    while (!is_rest_sample(program.body, before)) --before;
    m += "nearest earlier " + std::to_string(before);
    std::size_t after = from_sample + 1;
    while (after < program.body.samples.size() && !is_rest_sample(program.body, after)) ++after;
    m += after < program.body.samples.size() ? ", nearest later " + std::to_string(after) : ", none later";
    return PreflightFailure{FailureKind::program_invalid, m};
  }
  const double cycle_us = cycle_worst_case_us(timing, robot.bus.protocol);
  if (cycle_us > program.body.period_s * 1e6) {
    const char* cycle = robot.bus.protocol == robot::Protocol::v2
                            ? "one cycle (SYNC_WRITE and a SYNC_READ of every servo with its timeout) needs "
                            : "one cycle (SYNC_WRITE and one READ with its timeout) needs ";
    return PreflightFailure{FailureKind::program_invalid,
                            scara::concat(cycle, scara::format_fixed(cycle_us, 0), " us at ", std::to_string(timing.baud_rate),
                                            " bps, more than the period of ",
                                            scara::format_fixed(program.body.period_s * 1e6, 0), " us")};
  }
  return std::nullopt;
}

namespace {

// Reads length bytes from address of the servo being checked, tried again on a lost reply.
using RegisterRead = std::function<std::optional<std::vector<std::uint8_t>>(std::uint16_t, std::uint16_t)>;

const char* mode_name(std::uint8_t mode) {
  if (mode == reg2::kPositionMode) return "Position Control";
  if (mode == reg2::kExtendedPositionMode) return "Extended Position Control";
  return "neither position mode";
}

// Pre-flight's register checks of a Protocol 2.0 servo (docs/dynamixel.md, Protocol 2.0 servos):
// the 1.0 checks of check_servos in their 2.0 form, reads only; a refusal as text.
std::optional<std::string> check_protocol2_registers(const robot::RobotDescription& robot, std::size_t k,
                                                    const robot::SampledProgram& program, const RegisterRead& read,
                                                    const std::string& read_failure, ServoReport& s) {
  const robot::JointDescription& joint = robot.joints[k];
  const std::string name = servo_name(robot, k);
  auto settings = read(reg2::kReturnDelayTime, 3);  // Return Delay Time, Drive Mode, Operating Mode
  auto level = settings ? read(reg2::kStatusReturnLevel, 1) : std::nullopt;
  if (!level) return read_failure;
  s.return_delay_raw = (*settings)[0];
  s.drive_mode = (*settings)[1];
  s.operating_mode = (*settings)[2];
  s.status_return_level = (*level)[0];
  if (s.status_return_level < 1) return name + " has Status Return Level 0 (answers only PING); set it to 1 or 2";

  const bool multi_turn = joint.servo.mode == robot::ServoMode::multi_turn;
  const std::uint8_t wanted = multi_turn ? reg2::kExtendedPositionMode : reg2::kPositionMode;
  if (s.operating_mode != wanted)
    return name + " has Operating Mode (address 11) " + std::to_string(s.operating_mode) + " (" + mode_name(s.operating_mode) +
           "), the description says " + (multi_turn ? "multi-turn: needs 4 (Extended Position Control)" : "joint mode: needs 3 (Position Control)");
  // Reverse mode would mirror every goal and position; a time-based profile would read each
  // cycle's Profile Velocity as milliseconds (docs/dynamixel.md, streaming scheme).
  if (s.drive_mode & reg2::kDriveModeReverse)
    return name + " has Drive Mode (address 10) " + std::to_string(s.drive_mode) + " with the reverse bit; needs it clear (use the description's sign)";
  if (s.drive_mode & reg2::kDriveModeTimeBasedProfile)
    return name + " has Drive Mode (address 10) " + std::to_string(s.drive_mode) + " with the time-based profile bit; needs the velocity-based profile";

  auto offset = read(reg2::kHomingOffset, 4);
  if (!offset) return read_failure;
  s.homing_offset = int32_le(*offset, 0);
  if (s.homing_offset != 0) return name + " has Homing Offset (address 20) = " + std::to_string(s.homing_offset) + ", needs 0";

  auto limits = read(reg2::kMaxPositionLimit, 8);  // Max then Min Position Limit
  if (!limits) return read_failure;
  s.max_position_limit = int32_le(*limits, 0);
  s.min_position_limit = int32_le(*limits, 4);
  if (!multi_turn) {
    const std::string text = "position limits " + std::to_string(s.min_position_limit) + ".." + std::to_string(s.max_position_limit);
    for (std::size_t i = 0; i < program.samples.size(); ++i) {
      const std::int32_t goal = program.samples[i].goal_tick[k];
      if (goal < s.min_position_limit || goal > s.max_position_limit)
        return name + ": sample " + std::to_string(i) + " goal tick " + std::to_string(goal) + " is outside its " + text;
    }
  }

  // The e-Manual gives Velocity Limit as the largest Goal Velocity and does not say whether it
  // caps Profile Velocity too; a servo that capped it would lag the program, so none may exceed it.
  auto velocity_limit = read(reg2::kVelocityLimit, 4);
  if (!velocity_limit) return read_failure;
  const std::int32_t limit = int32_le(*velocity_limit, 0);
  for (std::size_t i = 0; i < program.samples.size(); ++i) {
    const std::uint16_t speed = program.samples[i].moving_speed[k];
    if (speed > limit)
      return name + " has Velocity Limit (address 44) " + std::to_string(limit) + ", below sample " + std::to_string(i) +
             "'s Profile Velocity " + std::to_string(speed) + " (0.229 rpm units)";
  }

  auto temperature_limit = read(reg2::kTemperatureLimit, 1);
  auto voltage_limits = temperature_limit ? read(reg2::kMaxVoltageLimit, 4) : std::nullopt;
  auto present = voltage_limits ? read(reg2::kPresentInputVoltage, 3) : std::nullopt;
  if (!present) return read_failure;
  s.temperature_limit_c = (*temperature_limit)[0];
  const int max_dv = make_word((*voltage_limits)[0], (*voltage_limits)[1]);
  const int min_dv = make_word((*voltage_limits)[2], (*voltage_limits)[3]);
  const int voltage_dv = make_word((*present)[0], (*present)[1]);
  s.max_voltage_dv = static_cast<std::uint8_t>(std::min(max_dv, 255));
  s.min_voltage_dv = static_cast<std::uint8_t>(std::min(min_dv, 255));
  s.voltage_dv = static_cast<std::uint8_t>(std::min(voltage_dv, 255));
  s.temperature_c = (*present)[2];
  if (voltage_dv < min_dv || voltage_dv > max_dv)
    return name + " supply is " + volts_text(voltage_dv) + " V, outside its limits " + volts_text(min_dv) + ".." + volts_text(max_dv) + " V";
  if (s.temperature_c >= s.temperature_limit_c)
    return name + " is at " + std::to_string(s.temperature_c) + " C, at or above its limit " + std::to_string(s.temperature_limit_c) + " C";

  auto hardware = read(reg2::kHardwareErrorStatus, 1);
  if (!hardware) return read_failure;
  if ((*hardware)[0] != 0)
    return name + " has Hardware Error Status (address 70) " + describe_hardware_error((*hardware)[0]) +
           "; it needs a REBOOT or a power cycle";

  auto position = read(reg2::kPresentPosition, reg2::kPositionBytes);
  if (!position) return read_failure;
  s.present_tick = decode_position(joint.servo, *position);
  if (!robot::servo_tick_range(joint.servo).contains(s.present_tick))
    return name + " present position " + std::to_string(s.present_tick) + " is outside the servo's range";
  return std::nullopt;
}

}  // namespace

Expected<PreflightReport, PreflightFailure> check_servos(Bus& bus, const robot::RobotDescription& robot,
                                                         const robot::SampledProgram& program) {
  PreflightReport report;
  // Pre-flight is not time-critical: a generous turnaround keeps a slow reply from being lost
  // (or taken for the next one). Streaming restores the caller's.
  const int streaming_turnaround_us = bus.timing().turnaround_us;
  bus.set_turnaround_us(std::max(streaming_turnaround_us, kPreflightTurnaroundUs));
  struct Restore {
    Bus& bus;
    int us;
    ~Restore() { bus.set_turnaround_us(us); }
  } restore{bus, streaming_turnaround_us};
  auto fail = [](std::string message) { return Unexpected(PreflightFailure{FailureKind::preflight_refused, std::move(message)}); };
  const robot::Protocol protocol = robot.bus.protocol;
  for (std::size_t k = 0; k < robot::kJointCount; ++k) {
    const robot::JointDescription& joint = robot.joints[k];
    const auto id = static_cast<std::uint8_t>(joint.servo.id);
    const std::string name = servo_name(robot, k);
    ServoReport& s = report.servos[k];

    // Each READ is tried up to three times: one lost reply must not refuse a healthy servo.
    // Error bits are collected and reported after the specific checks, which explain them.
    std::string failure;
    std::uint8_t error_bits = 0;
    auto read = [&](std::uint16_t address, std::uint16_t length) -> std::optional<std::vector<std::uint8_t>> {
      for (int attempt = 1;; ++attempt) {
        auto r = bus.read(id, address, length);
        if (r) {
          // 1.0: bits that add up; 2.0: an error number, the first one kept.
          error_bits = protocol == robot::Protocol::v2 && error_bits ? error_bits : static_cast<std::uint8_t>(error_bits | r->error);
          return std::move(r->data);
        }
        if (attempt == kPreflightAttempts) {
          failure = name + ": " + r.error().describe() + " (READ address " + std::to_string(address) + ", " +
                    std::to_string(kPreflightAttempts) + " tries)";
          return std::nullopt;
        }
      }
    };

    // The Checksum Error bit (2.0: the CRC error) says our PING reached the servo damaged on the wire: tried again.
    const auto garbled = [protocol](const auto& r) { return r && instruction_damaged(protocol, r->error); };
    auto ping = bus.ping(id);
    for (int attempt = 1; (!ping || garbled(ping)) && attempt < kPreflightAttempts; ++attempt) ping = bus.ping(id);
    if (!ping) return fail(name + " does not answer PING: " + ping.error().describe());
    const bool v2 = protocol == robot::Protocol::v2;
    if (garbled(ping))
      return fail(name + " received our PING damaged " + std::to_string(kPreflightAttempts) + " times (" +
                  (v2 ? "CRC error" : "Checksum Error bit") + "): check the cable, the connectors and the baud rate");
    const bool rejected = v2 ? protocol2::error_number(ping->error) == protocol2::ErrorNumber::instruction
                             : (ping->error & kErrorInstruction) != 0;
    if (rejected)
      return fail(name + " rejects PING as an undefined instruction (" + (v2 ? "instruction error" : "Instruction Error bit") +
                  "): not a Protocol " + robot::protocol_name(protocol) + " servo");
    error_bits |= ping->error;
    auto model = read(reg::kModelNumber, 2);  // address 0 in both protocols
    if (!model) return fail(failure);
    s.model_number = make_word((*model)[0], (*model)[1]);
    if (s.model_number != joint.servo.model->model_number)
      return fail(name + " is " + robot::model_number_text(protocol, s.model_number) + ", the description says " +
                  robot::model_number_text(protocol, joint.servo.model->model_number));
    if (v2) {
      if (auto refusal = check_protocol2_registers(robot, k, program, read, failure, s)) return fail(*refusal);
      report.max_return_delay_us = std::max(report.max_return_delay_us, 2 * s.return_delay_raw);
      bus.set_return_delay_us(report.max_return_delay_us);
      if (error_bits != 0) return fail(name + " reports " + describe_status_error(protocol, error_bits));
      continue;
    }
    auto settings = read(reg::kReturnDelayTime, 1);
    auto level = settings ? read(reg::kStatusReturnLevel, 1) : std::nullopt;
    if (!level) return fail(failure);
    s.return_delay_raw = (*settings)[0];
    s.status_return_level = (*level)[0];
    if (s.status_return_level < 1)
      return fail(name + " has Status Return Level 0 (answers only PING); set it to 1 or 2");
    report.max_return_delay_us = std::max(report.max_return_delay_us, 2 * s.return_delay_raw);
    bus.set_return_delay_us(report.max_return_delay_us);

    auto limits = read(reg::kCwAngleLimit, 4);  // CW and CCW Angle Limit
    if (!limits) return fail(failure);
    s.cw_angle_limit = make_word((*limits)[0], (*limits)[1]);
    s.ccw_angle_limit = make_word((*limits)[2], (*limits)[3]);
    const bool multi_turn_registers = joint.servo.model->has_multi_turn && s.cw_angle_limit == reg::kMultiTurnAngleLimit &&
                                      s.ccw_angle_limit == reg::kMultiTurnAngleLimit;
    const std::string limits_text = "CW/CCW angle limits " + std::to_string(s.cw_angle_limit) + "/" + std::to_string(s.ccw_angle_limit);
    if (joint.servo.mode == robot::ServoMode::multi_turn && !multi_turn_registers)
      return fail(name + " is not in multi-turn mode (" + limits_text + ", multi-turn needs 4095/4095)");
    if (joint.servo.mode == robot::ServoMode::joint) {
      if (multi_turn_registers) return fail(name + " is in multi-turn mode (" + limits_text + "), the description says joint mode");
      if (s.cw_angle_limit == 0 && s.ccw_angle_limit == 0)
        return fail(name + " is in wheel mode (" + limits_text + "), the description says joint mode");
      for (std::size_t i = 0; i < program.samples.size(); ++i) {
        const std::int32_t goal = program.samples[i].goal_tick[k];
        if (goal < s.cw_angle_limit || goal > s.ccw_angle_limit)
          return fail(name + ": sample " + std::to_string(i) + " goal tick " + std::to_string(goal) + " is outside its " + limits_text);
      }
    }

    if (joint.servo.model->has_multi_turn) {
      // A divider or an offset left by another tool scales or shifts every goal and every present
      // position alike, so nothing downstream could notice: the tick conversion assumes 1 and 0.
      auto scaling = read(reg::kMultiTurnOffset, 3);  // Multi Turn Offset (2 bytes), Resolution Divider
      if (!scaling) return fail(failure);
      s.multi_turn_offset = static_cast<std::int16_t>(make_word((*scaling)[0], (*scaling)[1]));
      s.resolution_divider = (*scaling)[2];
      if (s.multi_turn_offset != 0)
        return fail(name + " has Multi Turn Offset (address " + std::to_string(reg::kMultiTurnOffset) + ") = " + std::to_string(s.multi_turn_offset) + ", needs 0");
      if (s.resolution_divider != 1)
        return fail(name + " has Resolution Divider (address " + std::to_string(reg::kResolutionDivider) + ") = " + std::to_string(s.resolution_divider) + ", needs 1");
    }

    auto eeprom = read(reg::kTemperatureLimit, 3);  // Temperature Limit, Min and Max Voltage Limit
    if (!eeprom) return fail(failure);
    s.temperature_limit_c = (*eeprom)[0];
    s.min_voltage_dv = (*eeprom)[1];
    s.max_voltage_dv = (*eeprom)[2];
    auto present = read(reg::kPresentVoltage, 2);  // Present Voltage and Temperature
    if (!present) return fail(failure);
    s.voltage_dv = (*present)[0];
    s.temperature_c = (*present)[1];
    if (s.voltage_dv < s.min_voltage_dv || s.voltage_dv > s.max_voltage_dv)
      return fail(name + " supply is " + volts_text(s.voltage_dv) + " V, outside its limits " + volts_text(s.min_voltage_dv) + ".." +
                  volts_text(s.max_voltage_dv) + " V");
    if (s.temperature_c >= s.temperature_limit_c)
      return fail(name + " is at " + std::to_string(s.temperature_c) + " C, at or above its limit " +
                  std::to_string(s.temperature_limit_c) + " C");

    auto position = read(reg::kPresentPosition, 2);
    if (!position) return fail(failure);
    s.present_tick = decode_position(joint.servo, *position);
    if (!robot::servo_tick_range(joint.servo).contains(s.present_tick))
      return fail(name + " present position " + std::to_string(s.present_tick) + " is outside the servo's range");
    if (error_bits != 0) return fail(name + " reports " + describe_status_error(error_bits));
  }
  std::array<double, robot::kJointCount> q{};
  for (std::size_t k = 0; k < robot::kJointCount; ++k) q[k] = robot::tick_to_joint(robot.joints[k], report.servos[k].present_tick);
  report.present = robot::JointVector::from_array(q);
  return report;
}

}  // namespace scara::executor
