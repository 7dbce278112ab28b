#include "robot/servo_conversion.hpp"

#include <cmath>
#include <numbers>

namespace scara::robot {

TickRange servo_tick_range(const ServoConfig& servo) {
  const ServoModel& m = *servo.model;
  if (servo.mode == ServoMode::multi_turn) return {m.multi_turn_min_tick, m.multi_turn_max_tick};
  return {m.joint_min_tick, m.joint_max_tick};
}

// Motor radians per joint unit.
static double gear_ratio(const JointDescription& joint) {
  return joint.type == JointType::prismatic ? 2.0 * std::numbers::pi / joint.lead_mm_per_rev : 1.0;
}

double motor_angle_rad(const JointDescription& joint, double joint_value) {
  return gear_ratio(joint) * joint_value;
}

double joint_units_per_tick(const JointDescription& joint) {
  return 1.0 / (joint.servo.model->ticks_per_rad() * gear_ratio(joint));
}

TickConversion joint_to_tick(const JointDescription& joint, double joint_value) {
  TickConversion c;
  c.exact_tick = joint.servo.zero_tick +
                 joint.servo.sign * motor_angle_rad(joint, joint_value) * joint.servo.model->ticks_per_rad();
  c.tick = std::llround(c.exact_tick);
  c.rounding_error = tick_to_joint(joint, c.tick) - joint_value;
  return c;
}

double tick_to_joint(const JointDescription& joint, std::int64_t tick) {
  const double motor_rad =
      (static_cast<double>(tick) - joint.servo.zero_tick) / joint.servo.model->ticks_per_rad();
  return joint.servo.sign * motor_rad / gear_ratio(joint);
}

double joint_speed_to_moving_speed(const JointDescription& joint, double joint_speed) {
  return std::abs(joint_speed) * gear_ratio(joint) * joint.servo.model->speed_units_per_rad_s();
}

double moving_speed_to_joint_speed(const JointDescription& joint, double moving_speed) {
  return moving_speed / (joint.servo.model->speed_units_per_rad_s() * gear_ratio(joint));
}

}  // namespace scara::robot
