#pragma once
// Writing a robot description back as YAML: the description a calibration fitted, loadable by
// every tool like a hand-written one (README.md, "The description file").
#include <array>
#include <string>

#include "robot/description.hpp"

namespace scara::robot {

//! The description `base` (as read: its canonical form) with other link lengths and servo zero
//! ticks, as description YAML: every effective key written, keys sorted as in the canonical form,
//! numbers in shortest round-trip form, texts quoted. `comment` (lines without '#') heads the file
//! as a comment block. Reading the text back gives `links` and `zero_ticks` exactly.
std::string description_yaml(const RobotDescription& base, const Links& links,
                             const std::array<double, kJointCount>& zero_ticks, const std::string& comment);

}  // namespace scara::robot
