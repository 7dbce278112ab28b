#pragma once
// Planned joint-space moves the executor adds around a program: the approach from the present
// pose to the first sample (pen up first) and the pen lift after a stop. Pure functions.
#include <cstddef>
#include <vector>

#include "robot/description.hpp"
#include "robot/program.hpp"

namespace scara::executor {

//! One straight joint-space move, synchronised so every joint starts and ends together.
//!
//! Contract: q(t) = from + (to - from) s(t), s a trapezoidal profile from 0 to 1 whose speed and
//! acceleration keep every joint within fraction × its velocity and acceleration limits. Sampled
//! at period_s from t = 0, with the end repeated so the move ends at rest (two equal samples).
//! Goal ticks are joint_to_tick of q; Moving Speed is the speed that reaches each sample's goal
//! from the previous one in one period (at least 1, since 0 means full speed); a joint at rest
//! keeps the previous sample's Moving Speed.
std::vector<robot::ProgramSample> plan_joint_move(const robot::RobotDescription& robot, const robot::JointVector& from,
                                                  const robot::JointVector& to, double fraction, double period_s);

//! How long plan_joint_move's move takes (0 when nothing moves), without sampling it.
double joint_move_duration_s(const robot::RobotDescription& robot, const robot::JointVector& from,
                             const robot::JointVector& to, double fraction);

//! The d1 height the pen travels at: the description's travel height, else the highest d1 of
//! the program (its pen-up travel), never below d1_now.
double pen_up_d1_mm(const robot::RobotDescription& robot, const robot::SampledProgram& program, double d1_now_mm);

//! Present pose to `target`: lift d1 to lift_d1_mm, move the revolute joints, lower d1. Each
//! leg is a plan_joint_move; legs of zero length are left out. Segments: lift, travel, plunge.
robot::SampledProgram plan_approach(const robot::RobotDescription& robot, const robot::JointVector& present,
                                    const robot::JointVector& target, double lift_d1_mm, double fraction,
                                    double period_s);

//! How long plan_approach's three legs take, without sampling them.
double approach_duration_s(const robot::RobotDescription& robot, const robot::JointVector& present,
                           const robot::JointVector& target, double lift_d1_mm, double fraction);

}  // namespace scara::executor
