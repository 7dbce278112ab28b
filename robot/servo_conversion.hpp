#pragma once
// Joint values <-> servo ticks: the one place where ticks become angles (lead screw, sign, zero).
#include <cstdint>

#include "robot/description.hpp"

namespace scara::robot {

//! Goal ticks a servo accepts in its configured mode.
struct TickRange {
  std::int64_t min_tick = 0;
  std::int64_t max_tick = 0;
  bool contains(std::int64_t tick) const { return min_tick <= tick && tick <= max_tick; }
};

TickRange servo_tick_range(const ServoConfig& servo);

//! Motor shaft angle for a joint value: the joint angle itself, or (2 pi / lead) d1 (eq. 17).
double motor_angle_rad(const JointDescription& joint, double joint_value);

//! Joint value (mm or rad) that one tick moves.
double joint_units_per_tick(const JointDescription& joint);

struct TickConversion {
  double exact_tick = 0;       //!< the unrounded tick
  std::int64_t tick = 0;       //!< nearest tick (halves away from zero)
  double rounding_error = 0;   //!< joint value of tick minus the requested value (mm or rad)
};

//! Precondition: joint_value is finite. The range is not checked here (see servo_tick_range).
TickConversion joint_to_tick(const JointDescription& joint, double joint_value);
double tick_to_joint(const JointDescription& joint, std::int64_t tick);

//! Moving Speed units for a joint speed (mm/s or rad/s, sign ignored), unrounded.
double joint_speed_to_moving_speed(const JointDescription& joint, double joint_speed);
//! Joint speed (mm/s or rad/s) of one Moving Speed value.
double moving_speed_to_joint_speed(const JointDescription& joint, double moving_speed);

}  // namespace scara::robot
