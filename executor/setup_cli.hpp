#pragma once
// `scara-exec setup`: the command line of the chain set-up (executor/README.md).

namespace scara::executor {

//! argv[0] is "setup"; returns the exit code.
int run_setup_command(int argc, char** argv);

}  // namespace scara::executor
