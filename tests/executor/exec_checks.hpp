#pragma once
// Assertions the pty tests share about what the simulator received.
#include <gtest/gtest.h>

#include <vector>

#include "executor/dynamixel/control_table.hpp"
#include "executor/sim/pty_sim.hpp"
#include "robot/description.hpp"
#include "robot/servo_conversion.hpp"

namespace scara::executor::testing {

//! Every goal written to the servos (SYNC_WRITE of any phase: pre-torque, approach, program,
//! hold, lift; and any WRITE) lies inside its joint's limits exactly: the tick's joint value,
//! not the limit rounded to a tick (1e-12 is float rounding, as in robot::check_program). Every
//! SYNC_WRITE that carries Moving Speed (2.0: Profile Velocity) carries at least 1 (0 means "as
//! fast as possible").
inline void expect_safe_writes(const robot::RobotDescription& robot, const std::vector<LoggedInstruction>& log) {
  auto joint_of = [&](std::uint8_t id) -> const robot::JointDescription* {
    for (const robot::JointDescription& j : robot.joints)
      if (j.servo.id == id) return &j;
    return nullptr;
  };
  for (const LoggedGoal& g : goals_written(log)) {
    const robot::JointDescription* j = joint_of(g.id);
    ASSERT_NE(j, nullptr) << "goal for unknown servo " << int(g.id);
    const double q = robot::tick_to_joint(*j, g.goal_tick);
    EXPECT_GE(q, j->limits.min - 1e-12) << "servo " << int(g.id) << " goal tick " << g.goal_tick << " at t " << g.t_s;
    EXPECT_LE(q, j->limits.max + 1e-12) << "servo " << int(g.id) << " goal tick " << g.goal_tick << " at t " << g.t_s;
  }
  for (const LoggedInstruction& e : log) {
    const std::vector<std::uint8_t>& p = e.packet.parameters;
    const bool v2 = e.protocol == robot::Protocol::v2;
    const std::size_t header = v2 ? 4 : 2;  // address and length, 2 bytes each in Protocol 2.0
    if (static_cast<Instruction>(e.packet.code) != Instruction::sync_write || p.size() < header) continue;
    const std::size_t address = v2 ? make_word(p[0], p[1]) : p[0], length = v2 ? make_word(p[2], p[3]) : p[1];
    const std::size_t speed = v2 ? reg2::kProfileVelocity : reg::kMovingSpeed;  // 0 = no limit in both
    if (address > speed || address + length < speed + 2u) continue;
    for (std::size_t at = header; at + 1 + length <= p.size(); at += 1 + length) {
      const std::size_t speed_at = at + 1 + speed - address;
      EXPECT_GE(make_word(p[speed_at], p[speed_at + 1]) & (v2 ? 0xFFFF : 0x3FF), 1) << "servo " << int(p[at]) << " at t " << e.t_s;
    }
  }
}

}  // namespace scara::executor::testing
