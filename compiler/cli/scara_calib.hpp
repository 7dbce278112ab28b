#pragma once
// scara-calib as a function: the tool's main is a few lines around it.
#include <ostream>

namespace scara::compiler::cli {

//! Runs scara-calib with argv (argv[0] the program's name): its modes print to out, its
//! failures and warnings to err, "scara-calib: ..." first. Returns the documented exit code.
int run_scara_calib(int argc, const char* const* argv, std::ostream& out, std::ostream& err);

}  // namespace scara::compiler::cli
