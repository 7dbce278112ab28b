// Writing a description back: the fitted values read back exactly, every other value unchanged,
// fractional zero ticks accepted and converted in the one servo-model place.
#include "robot/description_write.hpp"

#include <gtest/gtest.h>

#include "robot/description_yaml.hpp"
#include "robot/servo_conversion.hpp"
#include "test_robot.hpp"

namespace scara::robot {
namespace {

TEST(DescriptionWrite, TheSameDescriptionReadsBackWithTheSameFingerprint) {
  const RobotDescription& r = testing::reference_robot();
  std::array<double, kJointCount> zeros{};
  for (std::size_t k = 0; k < kJointCount; ++k) zeros[k] = r.joints[k].servo.zero_tick;
  const std::string text = description_yaml(r, r.links, zeros, "a comment\n\nover lines");
  EXPECT_EQ(text.rfind("# a comment\n#\n# over lines\n", 0), 0u) << text;
  const auto back = parse_robot_description(text, "written.yaml");
  ASSERT_TRUE(back) << back.error().describe() << "\n" << text;
  EXPECT_EQ(back->fingerprint, r.fingerprint) << text;
  EXPECT_EQ(back->canonical_form, r.canonical_form);
}

TEST(DescriptionWrite, FittedLinksAndFractionalZeroTicksReadBackExactly) {
  const RobotDescription& r = testing::reference_robot();
  Links links = r.links;
  links.l3_mm = 109.51234567891234;
  links.l4_mm = 30.4041;
  const std::array<double, kJointCount> zeros{0, 2048, 2051.4137209, 508.25};
  const auto back = parse_robot_description(description_yaml(r, links, zeros, ""), "fitted.yaml");
  ASSERT_TRUE(back) << back.error().describe();
  EXPECT_EQ(back->links.l3_mm, links.l3_mm);
  EXPECT_EQ(back->links.l4_mm, links.l4_mm);
  for (std::size_t k = 0; k < kJointCount; ++k) EXPECT_EQ(back->joints[k].servo.zero_tick, zeros[k]) << k;
  EXPECT_NE(back->fingerprint, r.fingerprint);
  EXPECT_EQ(back->joints[3].servo.model, r.joints[3].servo.model);
  EXPECT_EQ(back->joints[0].servo.mode, ServoMode::multi_turn);
  // A fractional zero moves the joint value of every tick by the fraction, and the nearest tick of
  // a joint value by the same.
  const JointDescription& t3 = back->joints[2];
  EXPECT_NEAR(tick_to_joint(t3, 2051), (2051 - 2051.4137209) * joint_units_per_tick(t3), 1e-15);
  const TickConversion c = joint_to_tick(t3, 0.0);
  EXPECT_NEAR(c.exact_tick, 2051.4137209, 1e-9);
  EXPECT_EQ(c.tick, 2051);
}

TEST(DescriptionWrite, AZeroTickBeyondEveryServoIsStillRefused) {
  const RobotDescription& r = testing::reference_robot();
  const std::array<double, kJointCount> zeros{0, 2048, 2e6 + 0.5, 512};
  const auto back = parse_robot_description(description_yaml(r, r.links, zeros, ""), "far.yaml");
  ASSERT_FALSE(back);
  EXPECT_EQ(back.error().key, "joints.theta3.servo.zero_tick");
}

}  // namespace
}  // namespace scara::robot
