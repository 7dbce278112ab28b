#pragma once
// `scara-exec setup`: the command line of the chain set-up (executor/README.md). Its questions
// are answered on standard input.
#include <iosfwd>

namespace scara::executor {

//! argv[0] is "setup"; returns the exit code.
int run_setup_command(int argc, const char* const* argv, std::ostream& out, std::ostream& err);

}  // namespace scara::executor
