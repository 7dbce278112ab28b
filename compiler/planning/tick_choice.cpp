#include "compiler/planning/tick_choice.hpp"

#include <array>
#include <cmath>
#include <limits>

#include "compiler/planning/sampling.hpp"
#include "robot/kinematics.hpp"
#include "robot/program_check.hpp"
#include "robot/servo_conversion.hpp"

namespace scara::compiler {
namespace {

// One revolute joint's tick candidates at one sample: nearest first, then the other neighbour.
struct TickCandidates {
  std::array<std::int64_t, 2> tick{};
  std::array<double, 2> value{};  // the joint value at each tick
  int count = 0;
};

// The transition a -> b meets check_program's tick-velocity bound (the same expression) and
// needs a Moving Speed the servo accepts.
bool transition_ok(const robot::JointDescription& joint, std::int64_t a, std::int64_t b, double dt) {
  const double v_max = joint.limits.velocity * (1.0 + robot::ProgramCheckOptions{}.limit_tolerance);
  const double tick_v = (robot::tick_to_joint(joint, b) - robot::tick_to_joint(joint, a)) / dt;
  if (std::abs(tick_v) > v_max + robot::joint_units_per_tick(joint) / dt) return false;
  return a == b || moving_speed_for(joint, a, b, dt) <= joint.servo.model->moving_speed_max;
}

bool tick_allowed(const robot::JointDescription& joint, std::int64_t tick) {
  if (!robot::servo_tick_range(joint.servo).contains(tick)) return false;
  const double value = robot::tick_to_joint(joint, tick);
  return value >= joint.limits.min && value <= joint.limits.max;
}

geometry::PointMm fk_xy(const robot::RobotDescription& robot, const robot::JointVector& q) {
  const robot::ToolPose p = robot::forward_kinematics(robot.links, q);
  return {p.x_mm, p.y_mm};
}

}  // namespace

void choose_draw_ticks(const robot::RobotDescription& robot, robot::SampledProgram& program, double phi_tolerance_rad) {
  auto& samples = program.samples;
  const double dt = program.period_s;
  double rounding_phi = 0;
  for (std::size_t j = 1; j < robot::kJointCount; ++j) rounding_phi += 0.5 * robot::joint_units_per_tick(robot.joints[j]);
  const double phi_window = phi_tolerance_rad + rounding_phi;
  for (std::size_t k = 1; k < samples.size(); ++k) {
    robot::ProgramSample& s = samples[k];
    if (!s.pen_down) continue;
    const auto q = s.q.as_array();
    std::array<TickCandidates, robot::kJointCount> cand{};
    for (std::size_t j = 1; j < robot::kJointCount; ++j) {
      const robot::JointDescription& joint = robot.joints[j];
      const std::int64_t nearest = s.goal_tick[j];
      cand[j].tick[0] = nearest;
      cand[j].value[0] = robot::tick_to_joint(joint, nearest);
      cand[j].count = 1;
      const double exact = robot::joint_to_tick(joint, q[j]).exact_tick;
      const auto lo = static_cast<std::int64_t>(std::floor(exact)), hi = static_cast<std::int64_t>(std::ceil(exact));
      const std::int64_t other = nearest == lo ? hi : lo;
      if (other == nearest || !tick_allowed(joint, other)) continue;
      if (!transition_ok(joint, samples[k - 1].goal_tick[j], other, dt)) continue;
      if (k + 1 < samples.size() && !transition_ok(joint, other, samples[k + 1].goal_tick[j], dt)) continue;
      cand[j].tick[1] = other;
      cand[j].value[1] = robot::tick_to_joint(joint, other);
      cand[j].count = 2;
    }
    const geometry::PointMm planned = fk_xy(robot, s.q);
    const double phi_plan = q[1] + q[2] + q[3];
    double best = std::numeric_limits<double>::infinity();
    std::array<std::int64_t, robot::kJointCount> best_ticks{};
    for (int i2 = 0; i2 < cand[1].count; ++i2)
      for (int i3 = 0; i3 < cand[2].count; ++i3)
        for (int i4 = 0; i4 < cand[3].count; ++i4) {
          const std::array<std::int64_t, robot::kJointCount> t{s.goal_tick[0], cand[1].tick[i2], cand[2].tick[i3], cand[3].tick[i4]};
          const double theta2 = cand[1].value[i2], theta3 = cand[2].value[i3], theta4 = cand[3].value[i4];
          const bool nearest = i2 == 0 && i3 == 0 && i4 == 0;
          // Nearest rounding is always admissible; a neighbour must keep phi within the window.
          if (!nearest && std::abs(theta2 + theta3 + theta4 - phi_plan) > phi_window) continue;
          const geometry::PointMm p = fk_xy(robot, {s.q.d1_mm, theta2, theta3, theta4});
          const double e = std::hypot(p.x_mm - planned.x_mm, p.y_mm - planned.y_mm);
          if (e < best) best = e, best_ticks = t;
        }
    for (std::size_t j = 1; j < robot::kJointCount; ++j) s.goal_tick[j] = static_cast<std::int32_t>(best_ticks[j]);
  }
  assign_moving_speeds(robot, program);
}

}  // namespace scara::compiler
