#pragma once
// scara-robot: inspect a robot description, run forward and inverse kinematics from the shell.
#include <iosfwd>

namespace scara::robot {

//! Runs one scara-robot command line; returns its exit code (base/exit_codes.hpp).
int run_scara_robot(int argc, const char* const* argv, std::ostream& out, std::ostream& err);

}  // namespace scara::robot
