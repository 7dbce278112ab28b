#pragma once
// `scara-prog plot`: joint positions and velocities over time as an SVG, with the joint limits
// drawn when a robot is given and pen-down time shaded.
#include <string>

#include "robot/description.hpp"
#include "robot/program.hpp"

namespace scara::compiler::cli {

//! SVG text: one row per joint, position (left) and finite-difference velocity (right), in mm,
//! mm/s, deg and deg/s. Deterministic.
std::string program_plot_svg(const robot::SampledProgram& program, const robot::RobotDescription* robot,
                             const std::string& title);

}  // namespace scara::compiler::cli
