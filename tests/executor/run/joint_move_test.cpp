// Approach and lift moves: valid under check_program for random poses (fixed seed), pen up
// before any revolute joint moves, exact start and end.
#include "executor/run/joint_move.hpp"

#include <gtest/gtest.h>

#include <random>

#include "exec_fixture.hpp"
#include "robot/program_check.hpp"

namespace scara::executor {
namespace {

using namespace testing;

robot::JointVector random_pose(const robot::RobotDescription& robot, std::mt19937_64& random) {
  std::array<double, 4> q{};
  for (std::size_t k = 0; k < 4; ++k) {
    const robot::JointLimits& l = robot.joints[k].limits;
    q[k] = std::uniform_real_distribution<double>(l.min, l.max)(random);
  }
  return robot::JointVector::from_array(q);
}

robot::JointVector target_rest() { return {5.0, 0.1, 0.2, 0.3}; }

TEST(JointMove, ApproachIsValidStartsAtPresentEndsAtTargetLiftsFirst) {
  const robot::RobotDescription robot = sample_robot();
  std::mt19937_64 random(2026);
  for (int trial = 0; trial < 200; ++trial) {
    const robot::JointVector present = random_pose(robot, random);
    const robot::JointVector target = random_pose(robot, random);
    const double lift = std::max({present.d1_mm, target.d1_mm, 20.0});
    const double fraction = std::uniform_real_distribution<double>(0.1, 1.0)(random);
    const robot::SampledProgram move = plan_approach(robot, present, target, lift, fraction, 0.01);
    const auto violation = robot::check_program(robot, move);
    ASSERT_FALSE(violation) << "trial " << trial << ": " << violation->describe();
    EXPECT_EQ(move.samples.front().q.as_array(), present.as_array());
    EXPECT_EQ(move.samples.back().q.as_array(), target.as_array());
    for (std::size_t i = 1; i < move.samples.size(); ++i) {
      const auto& a = move.samples[i - 1].q;
      const auto& b = move.samples[i].q;
      const bool revolute_moves = a.theta2_rad != b.theta2_rad || a.theta3_rad != b.theta3_rad || a.theta4_rad != b.theta4_rad;
      if (revolute_moves) {
        ASSERT_EQ(a.d1_mm, lift) << "trial " << trial << " sample " << i;
        ASSERT_EQ(b.d1_mm, lift) << "trial " << trial << " sample " << i;
      }
    }
  }
}

// The durations pre-flight and the pen lift are bounded by, computed without sampling: the
// sampled moves' lengths, to within the period and the two samples at rest at each end.
TEST(JointMove, DurationsAreThoseOfTheSampledMoves) {
  const robot::RobotDescription robot = sample_robot();
  std::mt19937_64 random(29);
  for (int trial = 0; trial < 50; ++trial) {
    const robot::JointVector present = random_pose(robot, random);
    const robot::JointVector target = random_pose(robot, random);
    const double lift = std::max({present.d1_mm, target.d1_mm, 20.0});
    const double fraction = std::uniform_real_distribution<double>(0.01, 1.0)(random);
    const double move_s = joint_move_duration_s(robot, present, target, fraction);
    const double sampled_s = static_cast<double>(plan_joint_move(robot, present, target, fraction, 0.01).size() - 3) * 0.01;
    EXPECT_NEAR(move_s, sampled_s, 0.01) << "trial " << trial;
    const double approach_s = approach_duration_s(robot, present, target, lift, fraction);
    const double approach_sampled_s = static_cast<double>(plan_approach(robot, present, target, lift, fraction, 0.01).samples.size()) * 0.01;
    EXPECT_NEAR(approach_s, approach_sampled_s, 3 * 0.04) << "trial " << trial;
  }
  EXPECT_EQ(joint_move_duration_s(robot, target_rest(), target_rest(), 0.5), 0.0);
}

TEST(JointMove, StaysWithinTheFractionOfTheLimits) {
  const robot::RobotDescription robot = sample_robot();
  const robot::JointVector from{5.0, -1.0, 0.5, 0.2};
  const robot::JointVector to{5.0, 1.5, -0.5, 0.9};
  const double fraction = 0.25;
  const std::vector<robot::ProgramSample> s = plan_joint_move(robot, from, to, fraction, 0.01);
  double peak_v = 0;
  for (std::size_t i = 1; i < s.size(); ++i)
    peak_v = std::max(peak_v, std::abs(s[i].q.theta2_rad - s[i - 1].q.theta2_rad) / 0.01);
  EXPECT_LE(peak_v, fraction * robot.joints[1].limits.velocity * (1 + 1e-9));
  EXPECT_GT(peak_v, 0.9 * fraction * robot.joints[1].limits.velocity) << "a long move reaches its cruise speed";
  for (const robot::ProgramSample& sample : s)
    for (std::size_t k = 0; k < 4; ++k) EXPECT_GE(sample.moving_speed[k], 1) << "0 would mean full speed";
}

TEST(JointMove, PenUpHeightIsTheProgramsHighestD1) {
  const robot::RobotDescription robot = sample_robot();
  const formats::Program p = sample_program(robot);
  EXPECT_DOUBLE_EQ(pen_up_d1_mm(robot, p.body, 3.0), 10.0);
  EXPECT_DOUBLE_EQ(pen_up_d1_mm(robot, p.body, 12.0), 12.0) << "never lower than the present height";
}

}  // namespace
}  // namespace scara::executor
