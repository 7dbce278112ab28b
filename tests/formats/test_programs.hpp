#pragma once
// Programs for the formats and scara-prog tests: valid for samples/robot/scara.yaml (they pass
// robot::check_program), built from a smooth rest-to-rest joint motion.
#include <string>

#include "formats/program.hpp"
#include "robot/description.hpp"

namespace scara::test {

//! A rest-to-rest move of every joint from `from` to `to` over duration_s, sampled at period_s:
//! the first half an approach (pen up), the second half draw segment of ring 0 (pen down).
formats::Program smooth_program(const robot::RobotDescription& robot, const robot::JointVector& from,
                                const robot::JointVector& to, double duration_s, double period_s = 0.01);

//! The reference robot of samples/robot/scara.yaml.
robot::RobotDescription reference_robot();

}  // namespace scara::test
