#include "robot/servo_conversion.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "test_robot.hpp"
#include "robot/units.hpp"

namespace scara::robot {
namespace {

using testing::reference_robot;
constexpr double kDeg = robot::kRadPerDeg;

TEST(ServoModels, TableValues) {
  const ServoModel* ax = find_servo_model("AX-12A");
  const ServoModel* mx = find_servo_model("MX-28");
  ASSERT_TRUE(ax && mx);
  EXPECT_EQ(ax->model_number, 12);
  EXPECT_EQ(mx->model_number, 29);
  EXPECT_EQ(find_servo_model(std::uint16_t{29}), mx);
  EXPECT_EQ(find_servo_model("XL-320"), nullptr);
  EXPECT_NEAR(ax->ticks_per_rad() * kDeg, 1024.0 / 300.0, 1e-12);
  EXPECT_NEAR(mx->ticks_per_rad() * kDeg, 4096.0 / 360.0, 1e-12);
  EXPECT_EQ(mx->multi_turn_min_tick, -28672);
  EXPECT_EQ(mx->multi_turn_max_tick, 28672);
}

TEST(ServoModels, Protocol2ModelsAsTheEManualGivesThem) {
  const ServoModel* xl = find_servo_model("XL430-W250");
  const ServoModel* xm = find_servo_model("XM430-W350");
  const ServoModel* mx2 = find_servo_model("MX-28(2.0)");
  ASSERT_TRUE(xl && xm && mx2);
  EXPECT_EQ(find_servo_model(std::uint16_t{1060}), xl);
  EXPECT_EQ(find_servo_model(std::uint16_t{1020}), xm);
  EXPECT_EQ(find_servo_model(std::uint16_t{30}), mx2);
  for (const ServoModel* m : {xl, xm, mx2}) {
    EXPECT_EQ(m->protocol, Protocol::v2) << m->name;
    EXPECT_NEAR(m->ticks_per_rad() * kDeg, 4096.0 / 360.0, 1e-12) << m->name;
    EXPECT_EQ(m->multi_turn_max_tick, 1048575) << "Extended Position: +-256 rev";
    // Profile Velocity: 0.229 rpm a unit, so 1 rpm is 4.367 units.
    EXPECT_NEAR(m->speed_units_per_rad_s() * 2 * std::numbers::pi / 60.0, 1 / 0.229, 1e-9) << m->name;
    // The factory Velocity Limit is at least the no-load speed: a streamed speed up to it is accepted.
    EXPECT_GE(m->moving_speed_max * m->moving_speed_unit_rpm, m->no_load_speed_rpm - 0.5) << m->name;
  }
  EXPECT_EQ(find_servo_model("AX-12A")->protocol, Protocol::v1);
  EXPECT_EQ(find_servo_model("MX-28")->protocol, Protocol::v1);
}

TEST(ServoModels, AModelNumberIsNamedOnlyOnItsOwnProtocol) {
  EXPECT_EQ(robot::find_servo_model(robot::Protocol::v1, 12)->name, "AX-12A");
  EXPECT_EQ(robot::find_servo_model(robot::Protocol::v2, 12), nullptr);
  EXPECT_EQ(robot::model_number_text(robot::Protocol::v1, 29), "MX-28 (model number 29)");
  EXPECT_EQ(robot::model_number_text(robot::Protocol::v2, 1060), "XL430-W250 (model number 1060)");
  EXPECT_EQ(robot::model_number_text(robot::Protocol::v2, 29), "model number 29");
  EXPECT_EQ(robot::model_number_text(robot::Protocol::v1, 30), "model number 30");
}

TEST(TickConversion, ZeroTickAndCentre) {
  const RobotDescription& robot = reference_robot();
  EXPECT_EQ(joint_to_tick(robot.joints[1], 0).tick, 2048);
  EXPECT_EQ(joint_to_tick(robot.joints[3], 0).tick, 512);
  EXPECT_EQ(joint_to_tick(robot.joints[0], 0).tick, 0);
}

TEST(TickConversion, LeadScrewOneRevolutionIsFiveMillimetres) {
  const JointDescription& d1 = reference_robot().joints[0];
  EXPECT_EQ(joint_to_tick(d1, 5.0).tick, 4096);
  EXPECT_EQ(joint_to_tick(d1, 30.0).tick, 6 * 4096);
  EXPECT_DOUBLE_EQ(tick_to_joint(d1, 4096), 5.0);
  EXPECT_NEAR(joint_units_per_tick(d1), 5.0 / 4096, 1e-15);
}

TEST(TickConversion, RoundTripAtRangeEnds) {
  const RobotDescription& robot = reference_robot();
  for (const JointDescription& joint : robot.joints) {
    const TickRange range = servo_tick_range(joint.servo);
    for (std::int64_t tick : {range.min_tick, range.min_tick + 1, range.max_tick - 1, range.max_tick}) {
      const double value = tick_to_joint(joint, tick);
      const TickConversion back = joint_to_tick(joint, value);
      EXPECT_EQ(back.tick, tick);
      EXPECT_NEAR(back.exact_tick, static_cast<double>(tick), 1e-9);
      EXPECT_NEAR(back.rounding_error, 0, 1e-12);
    }
    for (double v : {joint.limits.min, joint.limits.max}) {
      const TickConversion c = joint_to_tick(joint, v);
      EXPECT_LE(std::abs(c.rounding_error), 0.5 * joint_units_per_tick(joint) * (1 + 1e-9));
      EXPECT_NEAR(tick_to_joint(joint, c.tick) - v, c.rounding_error, 1e-15);
    }
  }
}

TEST(TickConversion, SignReversesDirection) {
  JointDescription joint = reference_robot().joints[1];
  joint.servo.sign = -1;
  EXPECT_EQ(joint_to_tick(joint, 90 * kDeg).tick, 2048 - 1024);
  EXPECT_NEAR(tick_to_joint(joint, 1024), 90 * kDeg, 1e-12);
}

TEST(TickConversion, RoundingErrorIsReported) {
  const JointDescription& theta4 = reference_robot().joints[3];  // AX-12A: 0.293 deg per tick
  const TickConversion c = joint_to_tick(theta4, 0.1 * kDeg);
  EXPECT_EQ(c.tick, 512);
  EXPECT_NEAR(c.rounding_error, -0.1 * kDeg, 1e-15);
  EXPECT_NEAR(c.exact_tick, 512 + 0.1 * 1024 / 300.0, 1e-9);
}

TEST(MovingSpeed, UnitsFollowTheModel) {
  const RobotDescription& robot = reference_robot();
  // MX-28: 0.114 rpm per unit; 90 deg/s = 15 rpm = 131.6 units.
  EXPECT_NEAR(joint_speed_to_moving_speed(robot.joints[1], 90 * kDeg), 15 / 0.114, 1e-9);
  // d1: 5 mm/s is one revolution per second = 60 rpm.
  EXPECT_NEAR(joint_speed_to_moving_speed(robot.joints[0], 5), 60 / 0.114, 1e-9);
  EXPECT_NEAR(moving_speed_to_joint_speed(robot.joints[3], 100), 100 * 0.111 * 2 * std::numbers::pi / 60, 1e-12);
}

}  // namespace
}  // namespace scara::robot
