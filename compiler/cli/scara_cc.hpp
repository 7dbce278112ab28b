#pragma once
// scara-cc, the compiler: PHOTO -> PART.jprog (see --help and README.md).
#include <iosfwd>

namespace scara::compiler::cli {

//! Runs one scara-cc command line; returns its exit code (base/exit_codes.hpp).
int run_scara_cc(int argc, const char* const* argv, std::ostream& out, std::ostream& err);

}  // namespace scara::compiler::cli
