#include "report_test_programs.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "robot/servo_conversion.hpp"
#include "base/sha256.hpp"
#include "robot/units.hpp"

namespace scara::test {

formats::Program long_wandering_program(const robot::RobotDescription& robot, std::size_t samples, double period_s) {
  formats::Program p;
  p.header.generator = "report test";
  p.header.photo_sha256 = sha256_hex("photo");
  p.header.robot_name = robot.name;
  p.header.robot_fingerprint = robot.fingerprint;
  p.header.calibration_model = "affine";
  p.header.calibration_fingerprint = sha256_hex("calibration");
  p.header.options = {{"plan.feed", "20.000"}};
  p.header.summary.duration_s = static_cast<double>(samples - 1) * period_s;
  p.body.period_s = period_s;
  constexpr double kDeg = robot::kRadPerDeg;
  const std::array<double, robot::kJointCount> centre = {10, 20 * kDeg, 90 * kDeg, 0};
  const std::array<double, robot::kJointCount> amplitude = {2, 25 * kDeg, 30 * kDeg, 40 * kDeg};
  const std::array<double, robot::kJointCount> hz = {0.05, 0.0731, 0.1187, 0.0913};
  constexpr std::size_t kDraw = 3000, kTravel = 500;
  for (std::size_t i = 0; i < samples; ++i) {
    robot::ProgramSample s;
    s.t_s = static_cast<double>(i) * period_s;
    std::array<double, robot::kJointCount> q{};
    for (std::size_t j = 0; j < robot::kJointCount; ++j) {
      q[j] = centre[j] + amplitude[j] * std::sin(2 * std::numbers::pi * hz[j] * s.t_s + static_cast<double>(j));
      s.goal_tick[j] = static_cast<std::int32_t>(robot::joint_to_tick(robot.joints[j], q[j]).tick);
      s.moving_speed[j] = 100;
    }
    s.q = robot::JointVector::from_array(q);
    s.pen_down = i % (kDraw + kTravel) < kDraw;
    p.body.samples.push_back(s);
  }
  for (std::size_t first = 0; first < samples; first += kDraw + kTravel) {
    const std::size_t draw = std::min(kDraw, samples - first);
    p.body.segments.push_back({robot::SegmentKind::draw, static_cast<int>(p.body.segments.size() / 2), first, draw});
    if (first + draw < samples)
      p.body.segments.push_back(
          {robot::SegmentKind::travel, -1, first + draw, std::min(kTravel, samples - first - draw)});
  }
  return p;
}

}  // namespace scara::test
