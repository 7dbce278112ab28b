// Pre-flight's register checks of a Protocol 2.0 servo (docs/dynamixel.md, Protocol 2.0
// servos): the 1.0 checks in their 2.0 form, reads only.

#include "executor/dynamixel/control_table.hpp"
#include "executor/run/preflight.hpp"
#include "robot/servo_conversion.hpp"

namespace scara::executor {
namespace {

const char* mode_name(std::uint8_t mode) {
  if (mode == reg2::kPositionMode) return "Position Control";
  if (mode == reg2::kExtendedPositionMode) return "Extended Position Control";
  return "neither position mode";
}

}  // namespace

std::optional<std::string> check_servo_registers_v2(const robot::RobotDescription& robot, std::size_t k,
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

}  // namespace scara::executor
