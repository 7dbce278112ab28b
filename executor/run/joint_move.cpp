#include "executor/run/joint_move.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>

#include "robot/servo_conversion.hpp"

namespace scara::executor {
namespace {

using robot::JointId;
using robot::kJointCount;

// Unit-distance trapezoid: position at time t with peak speed v and acceleration a.
struct UnitTrapezoid {
  double v = 1, a = 1, t_ramp = 0, t_total = 0;
  UnitTrapezoid(double v_max, double a_max) : v(v_max), a(a_max) {
    if (v * v / a > 1.0) v = std::sqrt(a);  // triangle: never reaches v_max
    t_ramp = v / a;
    t_total = 2 * t_ramp + (1.0 - v * t_ramp) / v;
  }
  double s(double t) const {
    if (t <= 0) return 0;
    if (t >= t_total) return 1;
    if (t < t_ramp) return 0.5 * a * t * t;
    if (t > t_total - t_ramp) {
      const double r = t_total - t;
      return 1.0 - 0.5 * a * r * r;
    }
    return 0.5 * a * t_ramp * t_ramp + v * (t - t_ramp);
  }
};

// A joint at rest keeps the previous sample's Moving Speed, so a servo still a tick or two
// behind finishes at speed instead of crawling at Moving Speed 1.
robot::ProgramSample make_sample(const robot::RobotDescription& robot, const robot::JointVector& q,
                                 const robot::JointVector& previous, const std::array<std::uint16_t, kJointCount>& previous_speed,
                                 double period_s, double t_s) {
  robot::ProgramSample s;
  s.t_s = t_s;
  s.q = q;
  for (std::size_t k = 0; k < kJointCount; ++k) {
    const auto j = static_cast<JointId>(k);
    const robot::JointDescription& joint = robot.joint(j);
    s.goal_tick[k] = static_cast<std::int32_t>(robot::joint_to_tick(joint, q[j]).tick);
    const double units = robot::joint_speed_to_moving_speed(joint, (q[j] - previous[j]) / period_s);
    s.moving_speed[k] = static_cast<std::uint16_t>(std::clamp(std::ceil(units), 1.0, static_cast<double>(joint.servo.model->moving_speed_max)));
    if (q[j] == previous[j]) s.moving_speed[k] = std::max<std::uint16_t>(previous_speed[k], 1);
  }
  return s;
}

// The unit profile's peak speed and acceleration: the slowest joint's, relative to its distance;
// infinite when nothing moves.
std::pair<double, double> unit_limits(const robot::RobotDescription& robot, const robot::JointVector& from,
                                      const robot::JointVector& to, double fraction) {
  double v = std::numeric_limits<double>::infinity();
  double a = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < kJointCount; ++k) {
    const auto j = static_cast<JointId>(k);
    const double d = std::abs(to[j] - from[j]);
    if (d == 0) continue;
    v = std::min(v, fraction * robot.joint(j).limits.velocity / d);
    a = std::min(a, fraction * robot.joint(j).limits.acceleration / d);
  }
  return {v, a};
}

}  // namespace

double joint_move_duration_s(const robot::RobotDescription& robot, const robot::JointVector& from,
                             const robot::JointVector& to, double fraction) {
  const auto [v, a] = unit_limits(robot, from, to, fraction);
  return std::isfinite(v) ? UnitTrapezoid(v, a).t_total : 0.0;
}

std::vector<robot::ProgramSample> plan_joint_move(const robot::RobotDescription& robot, const robot::JointVector& from,
                                                  const robot::JointVector& to, double fraction, double period_s) {
  const auto [v, a] = unit_limits(robot, from, to, fraction);
  std::vector<robot::ProgramSample> samples;
  robot::JointVector previous = from;
  std::array<std::uint16_t, kJointCount> previous_speed{1, 1, 1, 1};
  auto push = [&](const robot::JointVector& q) {
    samples.push_back(make_sample(robot, q, previous, previous_speed, period_s, static_cast<double>(samples.size()) * period_s));
    previous = q;
    previous_speed = samples.back().moving_speed;
  };
  push(from);
  push(from);
  if (std::isfinite(v)) {
    const UnitTrapezoid profile(v, a);
    const auto steps = static_cast<std::size_t>(std::ceil(profile.t_total / period_s));
    const auto f = from.as_array();
    const auto t = to.as_array();
    for (std::size_t i = 1; i <= steps; ++i) {
      const double s = profile.s(static_cast<double>(i) * period_s);
      std::array<double, kJointCount> q{};
      for (std::size_t k = 0; k < kJointCount; ++k) q[k] = i == steps ? t[k] : f[k] + (t[k] - f[k]) * s;
      push(robot::JointVector::from_array(q));
    }
    push(to);
  }
  return samples;
}

double pen_up_d1_mm(const robot::RobotDescription& robot, const robot::SampledProgram& program, double d1_now_mm) {
  double lift = d1_now_mm;
  if (robot.pen) {
    lift = std::max(lift, robot.pen->travel_z_mm);
  } else {
    for (const robot::ProgramSample& s : program.samples) lift = std::max(lift, s.q.d1_mm);
  }
  return std::min(lift, robot.joint(JointId::d1).limits.max);
}

namespace {

using Leg = std::pair<robot::SegmentKind, std::pair<robot::JointVector, robot::JointVector>>;

// The approach's legs: lift d1, move the revolute joints, lower d1.
std::array<Leg, 3> approach_legs(const robot::JointVector& present, const robot::JointVector& target, double lift_d1_mm) {
  robot::JointVector lifted = present;
  lifted.d1_mm = lift_d1_mm;
  robot::JointVector above = target;
  above.d1_mm = lift_d1_mm;
  return {{
      {robot::SegmentKind::lift, {present, lifted}},
      {robot::SegmentKind::travel, {lifted, above}},
      {robot::SegmentKind::plunge, {above, target}},
  }};
}

}  // namespace

double approach_duration_s(const robot::RobotDescription& robot, const robot::JointVector& present,
                           const robot::JointVector& target, double lift_d1_mm, double fraction) {
  double total = 0;
  for (const auto& [kind, ends] : approach_legs(present, target, lift_d1_mm))
    total += joint_move_duration_s(robot, ends.first, ends.second, fraction);
  return total;
}

robot::SampledProgram plan_approach(const robot::RobotDescription& robot, const robot::JointVector& present,
                                    const robot::JointVector& target, double lift_d1_mm, double fraction,
                                    double period_s) {
  robot::SampledProgram out;
  out.period_s = period_s;
  for (const auto& [kind, ends] : approach_legs(present, target, lift_d1_mm)) {
    if (ends.first.as_array() == ends.second.as_array()) continue;
    std::vector<robot::ProgramSample> leg = plan_joint_move(robot, ends.first, ends.second, fraction, period_s);
    out.segments.push_back({kind, -1, out.samples.size(), leg.size()});
    for (robot::ProgramSample& s : leg) {
      s.t_s = static_cast<double>(out.samples.size()) * period_s;
      out.samples.push_back(s);
    }
  }
  if (out.samples.empty()) {  // already there: two samples at rest
    out.samples = plan_joint_move(robot, present, present, fraction, period_s);
    out.segments.push_back({robot::SegmentKind::approach, -1, 0, out.samples.size()});
  }
  return out;
}

}  // namespace scara::executor
