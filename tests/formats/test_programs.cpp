#include "test_programs.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include "robot/description_yaml.hpp"
#include "robot/servo_conversion.hpp"
#include "base/sha256.hpp"

namespace scara::test {

robot::RobotDescription reference_robot() {
  auto robot = robot::load_robot_description(std::string(SCARA_SAMPLES_DIR) + "/robot/scara.yaml");
  if (!robot) throw std::runtime_error(robot.error().describe());
  return *robot;
}

formats::Program smooth_program(const robot::RobotDescription& robot, const robot::JointVector& from,
                                const robot::JointVector& to, double duration_s, double period_s) {
  formats::Program p;
  p.header.generator = "scara-cc test";
  p.header.photo_sha256 = sha256_hex("photo");
  p.header.robot_name = robot.name;
  p.header.robot_fingerprint = robot.fingerprint;
  p.header.calibration_model = "affine";
  p.header.calibration_fingerprint = sha256_hex("calibration");
  p.header.options = {{"speed_fraction", "0.5"}, {"phi_deg", "0"}};
  p.header.notes = {"made by tests/formats/test_programs.cpp"};
  p.header.summary.duration_s = duration_s;
  p.header.summary.lifts = 1;
  p.body.period_s = period_s;

  const auto a = from.as_array();
  const auto b = to.as_array();
  // At rest at both ends: one repeated sample before and after the smoothstep move.
  const auto steps = static_cast<std::size_t>(std::llround(duration_s / period_s));
  const std::size_t n = steps + 3;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t k = std::clamp<std::size_t>(i, 1, steps + 1) - 1;
    const double u = static_cast<double>(k) / static_cast<double>(steps);
    const double s = u * u * (3 - 2 * u);
    const double ds_dt = 6 * u * (1 - u) / duration_s;
    robot::ProgramSample sample;
    sample.t_s = static_cast<double>(i) * period_s;
    std::array<double, robot::kJointCount> q{};
    for (std::size_t j = 0; j < robot::kJointCount; ++j) {
      q[j] = a[j] + (b[j] - a[j]) * s;
      const auto& joint = robot.joints[j];
      sample.goal_tick[j] = static_cast<std::int32_t>(robot::joint_to_tick(joint, q[j]).tick);
      const double units = std::ceil(robot::joint_speed_to_moving_speed(joint, std::abs(b[j] - a[j]) * ds_dt));
      sample.moving_speed[j] = static_cast<std::uint16_t>(std::max(1.0, units));
    }
    sample.q = robot::JointVector::from_array(q);
    sample.pen_down = i >= n / 2;
    p.body.samples.push_back(sample);
  }
  p.body.segments = {{robot::SegmentKind::approach, -1, 0, n / 2}, {robot::SegmentKind::draw, 0, n / 2, n - n / 2}};
  return p;
}

}  // namespace scara::test
