// Photo to program for the part classes with acute tips and short edges (stars, gear): the
// forward kinematics of the written program's pen-down goal ticks against the true outline, in
// both directions (every drawn point to the nearest true edge, every true point to the nearest
// drawn segment), at the reference camera's 0.565 mm/px. Fixed seeds.
#include <gtest/gtest.h>

#include <string>

#include "compiler/planning/plan.hpp"
#include "compiler/outline/outlines_mm.hpp"
#include "../planning/planning_test_robot.hpp"
#include "geometry/ring_ops.hpp"
#include "robot/kinematics.hpp"
#include "robot/servo_conversion.hpp"
#include "shape_classes.hpp"
#include "synthetic_photo.hpp"

namespace scara::compiler {
namespace {

// The drawn outline: each run of pen-down samples, FK of their goal ticks, one closed ring.
std::vector<geometry::ShapeMm> drawn_rings(const robot::RobotDescription& robot, const robot::SampledProgram& program) {
  std::vector<geometry::ShapeMm> rings;
  bool in_run = false;
  for (const robot::ProgramSample& s : program.samples) {
    if (!s.pen_down) {
      in_run = false;
      continue;
    }
    if (!in_run) rings.push_back({});
    in_run = true;
    std::array<double, 4> q{};
    for (std::size_t j = 0; j < 4; ++j) q[j] = robot::tick_to_joint(robot.joints[j], s.goal_tick[j]);
    const robot::ToolPose pose = robot::forward_kinematics(robot.links, robot::JointVector::from_array(q));
    rings.back().outer.points.push_back({pose.x_mm, pose.y_mm});
  }
  return rings;
}

class EndToEnd : public ::testing::TestWithParam<std::string> {};

// The goal: FK of the written ticks within 0.45 mm of the true outline both ways at blur <= 1 px,
// with a mild keystone and under the strong tilt and lens (40 px keystone, k1 -0.25); held here
// to the outlines' own 0.3 mm. These seeds measure 0.12-0.21 mm (mild) and 0.13-0.20 mm (tilt
// and lens; 0.42 mm, the 20° star, before its tips' vertices came from the wedge fit).
TEST_P(EndToEnd, TicksDrawTheTrueOutlineInBothDirections) {
  const std::string& name = GetParam();
  for (const scara::testing::Imaging* imaging : {&scara::testing::kMildImaging, &scara::testing::kTiltedLensImaging}) {
    for (int seed = 21; seed <= 22; ++seed) {
      std::vector<geometry::ShapeMm> shapes;
      for (const auto& c : scara::testing::shape_classes(0.31 * seed))
        if (c.name == name) shapes = c.shapes;
      ASSERT_FALSE(shapes.empty()) << name;
      const auto scene = scara::testing::class_scene(std::move(shapes), *imaging, seed);
      const auto outlines = extract_outlines(scara::testing::render(scene), scara::testing::truth_calibration(scene), scene.lens, {});
      ASSERT_TRUE(outlines) << outlines.error().message;
      const auto plan = plan_program(compiler::testing::reference_robot(), outlines->shapes_mm, PlanOptions{});
      ASSERT_TRUE(plan) << plan.error().describe();
      const auto drawn = drawn_rings(compiler::testing::reference_robot(), plan->program);
      ASSERT_EQ(drawn.size(), scene.shapes_mm.size()) << name;
      const std::string where = name + ", " + imaging->name + ", seed " + std::to_string(seed);
      EXPECT_LE(geometry::boundary_distance(drawn, scene.shapes_mm, 0.05).max_mm, 0.3) << where << ": drawn -> truth";
      EXPECT_LE(geometry::boundary_distance(scene.shapes_mm, drawn, 0.05).max_mm, 0.3) << where << ": truth -> drawn";
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Classes, EndToEnd,
                         ::testing::Values("star5-36", "star6-60", "star7-45", "star11-28", "star12-20", "gear8"),
                         [](const auto& info) {
                           std::string n = info.param;
                           for (char& c : n)
                             if (c == '-') c = '_';
                           return n;
                         });

}  // namespace
}  // namespace scara::compiler
