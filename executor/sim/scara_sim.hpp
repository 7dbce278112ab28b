#pragma once
// scara-sim: a simulated Dynamixel servo chain on a pseudo-terminal, for scara-exec without hardware.
#include <iosfwd>

namespace scara::executor {

//! Runs one scara-sim command line until SIGINT or SIGTERM; returns its exit code
//! (base/exit_codes.hpp). The pty's path is out's first line.
int run_scara_sim(int argc, const char* const* argv, std::ostream& out, std::ostream& err);

}  // namespace scara::executor
