#include "executor/run/catch_up.hpp"

#include <algorithm>
#include <cmath>

#include "robot/servo_conversion.hpp"

namespace scara::executor {

CatchUp::CatchUp(const robot::RobotDescription& robot) {
  for (std::size_t k = 0; k < robot::kJointCount; ++k) {
    const robot::JointDescription& joint = robot.joints[k];
    limit_[k] = joint.limits.following_error;
    // Rounded down: never past the velocity limit, which check_program holds every sample to.
    const double units = std::floor(robot::joint_speed_to_moving_speed(joint, joint.limits.velocity));
    catch_up_speed_[k] = static_cast<std::uint16_t>(std::clamp(units, 1.0, static_cast<double>(joint.servo.model->moving_speed_max)));
  }
}

void CatchUp::on_error(std::size_t k, double error) {
  if (error > kHoldShare * limit_[k]) behind_[k] = true;
  else if (error <= kReleaseShare * limit_[k]) behind_[k] = false;
}

bool CatchUp::holding() const { return std::any_of(behind_.begin(), behind_.end(), [](bool b) { return b; }); }

std::array<std::uint16_t, robot::kJointCount> CatchUp::speeds(const std::array<std::uint16_t, robot::kJointCount>& planned) const {
  std::array<std::uint16_t, robot::kJointCount> out = planned;
  for (std::size_t k = 0; k < robot::kJointCount; ++k)
    if (behind_[k]) out[k] = std::max(planned[k], catch_up_speed_[k]);
  return out;
}

void ResumeRamp::start() {
  cycle_ = 0;
  progress_ = kResumeRampPeriods;  // half a sample ahead: the ramp's first cycle moves on
}

bool ResumeRamp::advance() {
  if (!active()) return true;
  progress_ += kResumeRampPeriods + cycle_++;
  if (progress_ < 2 * kResumeRampPeriods) return false;
  progress_ -= 2 * kResumeRampPeriods;
  return true;
}

}  // namespace scara::executor
