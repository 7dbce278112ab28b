#pragma once
// Pre-flight: everything checked before any torque is enabled or any goal is written.
// Program checks need no bus (also for --dry-run); servo checks only read (PING and READ).
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "executor/dynamixel/bus.hpp"
#include "executor/run/failure.hpp"
#include "formats/program.hpp"
#include "robot/description.hpp"
#include "robot/joints.hpp"

namespace scara::executor {

//! Why pre-flight refused.
struct PreflightFailure {
  FailureKind kind = FailureKind::preflight_refused;  //!< program_invalid for the program, preflight_refused for the servos
  std::string message;  //!< one line naming the servo or sample
};

//! Bytes of one cycle's SYNC_WRITE: Goal Position + Moving Speed (1.0) or Profile Velocity +
//! Goal Position (2.0, without byte stuffing) for every servo.
std::size_t goal_sync_write_bytes(robot::Protocol protocol);
//! Bytes of one cycle's reads: one READ and its status (1.0), or a SYNC_READ of every servo
//! and their statuses (2.0).
std::size_t cycle_read_bytes(robot::Protocol protocol);

//! Worst-case time of one streaming cycle: the SYNC_WRITE of 4 servos on the wire and the reads
//! of Present Position up to their timeout (wire, return delays, turnaround), µs.
double cycle_worst_case_us(const ReplyTiming& timing, robot::Protocol protocol);

//! True when sample i is at rest: i = 0, or its goals equal its predecessor's in every joint.
bool is_rest_sample(const robot::SampledProgram& program, std::size_t i);

//! The program against the robot: fingerprint, check_program, the resume sample (inside the
//! program and at rest, so that the approach's stop joins the program as the program itself
//! does), the bus budget of one cycle at the baud rate.
std::optional<PreflightFailure> check_program_for_robot(const robot::RobotDescription& robot,
                                                        const formats::Program& program, std::size_t from_sample,
                                                        const ReplyTiming& timing);

//! What the servos reported.
struct ServoReport {
  std::uint16_t model_number = 0;
  std::uint8_t return_delay_raw = 0;   //!< register 5, 2 µs units
  std::uint8_t status_return_level = 2;
  std::uint16_t cw_angle_limit = 0;
  std::uint16_t ccw_angle_limit = 0;
  std::int16_t multi_turn_offset = 0;  //!< register 20 (MX only), ticks; must be 0
  std::uint8_t resolution_divider = 1; //!< register 22 (MX only); must be 1
  std::uint8_t operating_mode = 0;     //!< 2.0: register 11, 3 or 4 as the mode says
  std::uint8_t drive_mode = 0;         //!< 2.0: register 10; must be 0 (normal direction, velocity-based profile)
  std::int32_t homing_offset = 0;      //!< 2.0: register 20; must be 0
  std::int32_t min_position_limit = 0; //!< 2.0: registers 52 and 48
  std::int32_t max_position_limit = 0;
  std::uint8_t temperature_limit_c = 0;
  std::uint8_t min_voltage_dv = 0;
  std::uint8_t max_voltage_dv = 0;
  std::uint8_t voltage_dv = 0;
  std::uint8_t temperature_c = 0;
  std::int32_t present_tick = 0;       //!< signed in multi-turn mode
};

struct PreflightReport {
  std::array<ServoReport, robot::kJointCount> servos{};
  robot::JointVector present;          //!< the present pose, from the present ticks
  int max_return_delay_us = 0;
};

//! "servo ID (joint name)" of joint k, as every message names a servo.
std::string servo_name(const robot::RobotDescription& robot, std::size_t k);

//! Voltage registers count 0.1 V.
inline constexpr double kDecivoltsPerVolt = 10.0;
//! A voltage register's value as volts, "11.9".
std::string volts_text(int decivolts);

//! Reads a present position register (its bytes as read) as the servo's mode and protocol mean it.
std::int32_t decode_position(const robot::ServoConfig& servo, std::span<const std::uint8_t> data);

//! PING, model number, status return level, angle limits against the mode and the program's
//! goal range, Multi Turn Offset 0 and Resolution Divider 1 on MX servos, voltage and temperature against the servo's limits, present positions.
//! Reads only. The program supplies the goal ticks that must lie inside the angle limits.
Expected<PreflightReport, PreflightFailure> check_servos(Bus& bus, const robot::RobotDescription& robot,
                                                         const robot::SampledProgram& program);

}  // namespace scara::executor
