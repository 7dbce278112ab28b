#pragma once
// scara-prog, the program review tool: info, check, diff, csv, plot (see --help).
#include <iosfwd>

namespace scara::compiler::cli {

//! Runs one scara-prog command line; returns the exit code (base/exit_codes.hpp; diff: 0 equal,
//! 1 different, 2 error).
int run_scara_prog(int argc, const char* const* argv, std::ostream& out, std::ostream& err);

}  // namespace scara::compiler::cli
