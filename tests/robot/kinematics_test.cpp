#include "robot/kinematics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "test_robot.hpp"
#include "robot/units.hpp"

namespace scara::robot {
namespace {

using testing::reference_robot;
constexpr double kDeg = robot::kRadPerDeg;

JointVector random_joints(std::mt19937_64& rng, const RobotDescription& robot, Elbow elbow) {
  auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  const auto& j = robot.joints;
  JointVector q;
  q.d1_mm = uniform(j[0].limits.min, j[0].limits.max);
  q.theta2_rad = uniform(j[1].limits.min, j[1].limits.max);
  // Stay a hair away from theta3 = 0, where both branches meet.
  q.theta3_rad = elbow == Elbow::positive ? uniform(1e-6, j[2].limits.max) : uniform(j[2].limits.min, -1e-6);
  q.theta4_rad = uniform(j[3].limits.min, j[3].limits.max);
  return q;
}

TEST(ForwardKinematics, HandCheckedPoses) {
  const Links& l = reference_robot().links;  // 30, 130, 110, 30
  ToolPose p = forward_kinematics(l, {0, 0, 0, 0});
  EXPECT_DOUBLE_EQ(p.x_mm, 300.0);
  EXPECT_DOUBLE_EQ(p.y_mm, 0.0);
  EXPECT_DOUBLE_EQ(p.phi_rad, 0.0);

  p = forward_kinematics(l, {12.5, 90 * kDeg, 0, 0});
  EXPECT_NEAR(p.x_mm, 30.0, 1e-12);
  EXPECT_NEAR(p.y_mm, 270.0, 1e-12);
  EXPECT_DOUBLE_EQ(p.z_mm, 12.5);

  // Elbow at a right angle: link 3 and the tool point straight up from the end of link 2.
  p = forward_kinematics(l, {0, 0, 90 * kDeg, 0});
  EXPECT_NEAR(p.x_mm, 160.0, 1e-12);
  EXPECT_NEAR(p.y_mm, 140.0, 1e-12);
  EXPECT_NEAR(p.phi_rad, 90 * kDeg, 1e-15);

  // Folded back: 30 + 130 - 110 + 30 along x, tool pointing along +x again.
  p = forward_kinematics(l, {0, 0, 180 * kDeg, 180 * kDeg});
  EXPECT_NEAR(p.x_mm, 80.0, 1e-12);
  EXPECT_NEAR(p.y_mm, 0.0, 1e-12);
}

TEST(ForwardKinematics, DhProductEqualsClosedForm) {
  const RobotDescription& robot = reference_robot();
  std::mt19937_64 rng(20261213);
  for (int i = 0; i < 10000; ++i) {
    const JointVector q = random_joints(rng, robot, i % 2 ? Elbow::positive : Elbow::negative);
    const Eigen::Matrix4d t = forward_kinematics_dh(robot.links, q);
    const ToolPose p = forward_kinematics(robot.links, q);
    ASSERT_NEAR(t(0, 3), p.x_mm, 1e-10);
    ASSERT_NEAR(t(1, 3), p.y_mm, 1e-10);
    ASSERT_NEAR(t(2, 3), p.z_mm, 1e-12);
    // A rotation about z by phi; the paper's r12 = +sin is a typo: it is -sin(phi).
    ASSERT_NEAR(t(0, 0), std::cos(p.phi_rad), 1e-12);
    ASSERT_NEAR(t(0, 1), -std::sin(p.phi_rad), 1e-12);
    ASSERT_NEAR(t(1, 0), std::sin(p.phi_rad), 1e-12);
    ASSERT_NEAR(t(1, 1), std::cos(p.phi_rad), 1e-12);
    ASSERT_NEAR(t(2, 2), 1.0, 1e-15);
  }
}

TEST(InverseKinematics, MatchesThePapersAcosFormOnGenericPoses) {
  const Links& l = reference_robot().links;
  const ToolPose pose{150, 120, 5, 30 * kDeg};
  // Eq. 8-16 exactly as printed.
  const double xb = pose.x_mm - l.l1_mm - l.l4_mm * std::cos(pose.phi_rad);
  const double yb = pose.y_mm - l.l4_mm * std::sin(pose.phi_rad);
  const double r2 = xb * xb + yb * yb;
  const double theta3 = std::numbers::pi - std::acos((l.l2_mm * l.l2_mm + l.l3_mm * l.l3_mm - r2) / (2 * l.l2_mm * l.l3_mm));
  const double alpha = std::acos((l.l2_mm * l.l2_mm + r2 - l.l3_mm * l.l3_mm) / (2 * l.l2_mm * std::sqrt(r2)));
  const double theta2 = std::atan2(yb, xb) - alpha;
  const double theta4 = pose.phi_rad - theta2 - theta3;

  auto q = inverse_kinematics_unlimited(l, pose, Elbow::positive);
  ASSERT_TRUE(q);
  EXPECT_NEAR(q->theta2_rad, theta2, 1e-12);
  EXPECT_NEAR(q->theta3_rad, theta3, 1e-12);
  EXPECT_NEAR(q->theta4_rad, theta4, 1e-12);
  EXPECT_DOUBLE_EQ(q->d1_mm, 5);

  auto mirror = inverse_kinematics_unlimited(l, pose, Elbow::negative);
  ASSERT_TRUE(mirror);
  EXPECT_NEAR(mirror->theta3_rad, -theta3, 1e-12);
  EXPECT_NEAR(mirror->theta2_rad, std::atan2(yb, xb) + alpha, 1e-12);
}

void round_trip(Elbow elbow, std::uint64_t seed) {
  const RobotDescription& robot = reference_robot();
  std::mt19937_64 rng(seed);
  double worst_mm = 0, worst_phi = 0;
  for (int i = 0; i < 100000; ++i) {
    const JointVector q = random_joints(rng, robot, elbow);
    const ToolPose pose = forward_kinematics(robot.links, q);
    auto solved = inverse_kinematics(robot, pose, elbow);
    ASSERT_TRUE(solved) << "pose " << i << ": " << solved.error().describe();
    const ToolPose back = forward_kinematics(robot.links, *solved);
    worst_mm = std::max(worst_mm, std::hypot(back.x_mm - pose.x_mm, back.y_mm - pose.y_mm));
    worst_phi = std::max(worst_phi, std::abs(std::remainder(back.phi_rad - pose.phi_rad, 2 * std::numbers::pi)));
    ASSERT_EQ(back.z_mm, pose.z_mm);
    // Inside the limits each branch has one solution: the joints themselves come back.
    ASSERT_NEAR(solved->theta2_rad, q.theta2_rad, 1e-9);
    ASSERT_NEAR(solved->theta3_rad, q.theta3_rad, 1e-9);
    ASSERT_NEAR(solved->theta4_rad, q.theta4_rad, 1e-9);
  }
  EXPECT_LE(worst_mm, 1e-9);
  EXPECT_LE(worst_phi, 1e-12);
}

TEST(InverseKinematics, RoundTripPositiveElbow) { round_trip(Elbow::positive, 1); }
TEST(InverseKinematics, RoundTripNegativeElbow) { round_trip(Elbow::negative, 2); }

TEST(InverseKinematics, BeyondOuterReachIsRefusedNotClamped) {
  const RobotDescription& robot = reference_robot();
  // Full extension along x is exactly reachable; a nanometre beyond is not.
  EXPECT_TRUE(inverse_kinematics_unlimited(robot.links, {300, 0, 0, 0}, Elbow::positive));
  auto q = inverse_kinematics(robot, {300 + 1e-6, 0, 0, 0}, Elbow::positive);
  ASSERT_FALSE(q);
  EXPECT_EQ(q.error().kind, IkFailure::Kind::beyond_outer_reach);
  EXPECT_NEAR(q.error().wrist_radius_mm, 240 + 1e-6, 1e-9);
  EXPECT_DOUBLE_EQ(q.error().reach_bound_mm, 240);
  EXPECT_NE(q.error().describe().find("outer reach"), std::string::npos);
}

TEST(InverseKinematics, InsideInnerReachIsRefused) {
  const RobotDescription& robot = reference_robot();
  // Wrist 5 mm from axis 2, the inner bound is |130 - 110| = 20 mm.
  auto q = inverse_kinematics(robot, {30 + 5 + 30, 0, 0, 0}, Elbow::positive);
  ASSERT_FALSE(q);
  EXPECT_EQ(q.error().kind, IkFailure::Kind::inside_inner_reach);
  EXPECT_NEAR(q.error().wrist_radius_mm, 5, 1e-12);
}

TEST(InverseKinematics, JointLimitIsNamed) {
  const RobotDescription& robot = reference_robot();
  // Wrist 25 mm from axis 2: reachable, but theta3 = 172.8 deg > 150 deg.
  auto q = inverse_kinematics(robot, {30 + 25 + 30, 0, 0, 0}, Elbow::positive);
  ASSERT_FALSE(q);
  EXPECT_EQ(q.error().kind, IkFailure::Kind::joint_limit);
  EXPECT_EQ(q.error().joint, JointId::theta3);
  EXPECT_NEAR(q.error().limit, 150 * kDeg, 1e-12);
  EXPECT_NE(q.error().describe().find("theta3"), std::string::npos);
  // The same pose, unlimited, exists.
  EXPECT_TRUE(inverse_kinematics_unlimited(robot.links, {30 + 25 + 30, 0, 0, 0}, Elbow::positive));

  // d1 out of its 0..30 mm travel.
  auto z = inverse_kinematics(robot, {200, 50, 31, 0}, Elbow::positive);
  ASSERT_FALSE(z);
  EXPECT_EQ(z.error().joint, JointId::d1);
}

TEST(InverseKinematics, NotFiniteInputIsRefused) {
  const RobotDescription& robot = reference_robot();
  auto q = inverse_kinematics(robot, {std::nan(""), 0, 0, 0}, Elbow::positive);
  ASSERT_FALSE(q);
  EXPECT_EQ(q.error().kind, IkFailure::Kind::not_finite);
  EXPECT_FALSE(inverse_kinematics(robot, {200, 0, 0, INFINITY}, Elbow::negative));
}

TEST(InverseKinematics, WholeTurnShiftBringsAngleInsideLimits) {
  RobotDescription robot = reference_robot();
  // Limits 100..300 deg on theta4: the wrapped solution -90 deg must come back as 270 deg.
  robot.joints[3].limits.min = 100 * kDeg;
  robot.joints[3].limits.max = 300 * kDeg;
  const JointVector q{0, 0, 90 * kDeg, 270 * kDeg};
  const ToolPose pose = forward_kinematics(robot.links, q);
  auto solved = inverse_kinematics(robot, pose, Elbow::positive);
  ASSERT_TRUE(solved) << solved.error().describe();
  EXPECT_NEAR(solved->theta4_rad, 270 * kDeg, 1e-9);
}

TEST(ReachMargin, MeasuresDistanceToTheAnnulusAndLimits) {
  const RobotDescription& robot = reference_robot();
  const ReachMargin full = reach_margin(robot, {300, 0, 0, 0}, Elbow::positive);
  EXPECT_NEAR(full.outer_mm, 0, 1e-12);
  EXPECT_NEAR(full.radial_mm(), 0, 1e-12);
  const ReachMargin mid = reach_margin(robot, {160, 140, 10, 90 * kDeg}, Elbow::positive);
  EXPECT_NEAR(mid.outer_mm, 240 - std::hypot(130, 110), 1e-9);
  EXPECT_NEAR(mid.joint[0], 10, 1e-12);                 // d1 = 10 of 0..30
  EXPECT_NEAR(mid.joint[2], 60 * kDeg, 1e-9);           // theta3 = 90 of 150
  const ReachMargin out = reach_margin(robot, {400, 0, 0, 0}, Elbow::positive);
  EXPECT_LT(out.radial_mm(), 0);
}

// The planner makes one wrist offset per phi and reuses it: the same bits as the per-pose calls.
TEST(WristOffset, GivesExactlyThePerPoseIkAndReachMargin) {
  const RobotDescription& robot = reference_robot();
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> xy(-320, 320), phi(-4, 4);
  int solved = 0;
  for (int k = 0; k < 2000; ++k) {
    const ToolPose pose{xy(rng), xy(rng), 5, phi(rng)};
    const WristOffset offset = wrist_offset(robot.links, pose.phi_rad);
    for (Elbow e : {Elbow::positive, Elbow::negative}) {
      const auto plain = inverse_kinematics_unlimited(robot.links, pose, e);
      const auto reused = inverse_kinematics_unlimited(robot.links, pose, e, offset);
      ASSERT_EQ(plain.has_value(), reused.has_value());
      if (plain) {
        ++solved;
        EXPECT_EQ(plain->as_array(), reused->as_array());
        const ToolPose back = forward_kinematics(robot.links, *reused);
        EXPECT_NEAR(back.x_mm, pose.x_mm, 1e-9);
        EXPECT_NEAR(back.y_mm, pose.y_mm, 1e-9);
      } else {
        EXPECT_EQ(plain.error().kind, reused.error().kind);
        EXPECT_EQ(plain.error().wrist_radius_mm, reused.error().wrist_radius_mm);
      }
      const ReachMargin a = reach_margin(robot, pose, e), b = reach_margin(robot, pose, e, offset);
      EXPECT_EQ(a.outer_mm, b.outer_mm);
      EXPECT_EQ(a.inner_mm, b.inner_mm);
      EXPECT_EQ(a.joint, b.joint);
    }
  }
  EXPECT_GT(solved, 500);  // both outcomes are exercised
  EXPECT_LT(solved, 3500);
}

TEST(ReachAnnulus, FromLinkLengths) {
  const Links& l = reference_robot().links;
  EXPECT_DOUBLE_EQ(wrist_reach_annulus(l).inner_mm, 20);
  EXPECT_DOUBLE_EQ(wrist_reach_annulus(l).outer_mm, 240);
  EXPECT_DOUBLE_EQ(tool_reach_annulus(l).inner_mm, 0);
  EXPECT_DOUBLE_EQ(tool_reach_annulus(l).outer_mm, 270);
}

}  // namespace
}  // namespace scara::robot
