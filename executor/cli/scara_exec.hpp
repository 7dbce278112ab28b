#pragma once
// scara-exec: streams a JPROG program to the arm's servos (or the simulator) with pre-flight
// checks, a planned approach, fault stops and a per-cycle log; `scara-exec setup` sets the chain up.
#include <iosfwd>

namespace scara::executor {

//! Runs one scara-exec command line; returns its exit code (base/exit_codes.hpp). The progress
//! display of a run goes to the process's standard output, the summary to out.
int run_scara_exec(int argc, const char* const* argv, std::ostream& out, std::ostream& err);

}  // namespace scara::executor
