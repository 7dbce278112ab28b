#include <iostream>

#include "compiler/cli/failure_exit_codes.hpp"
#include "compiler/verify/scara_verify.hpp"
#include "formats/atomic_file.hpp"
#include "base/out_of_memory.hpp"

int main(int argc, char** argv) {
  scara::formats::guard_outputs();
  return scara::run_guarded(
      "scara-verify", std::cerr, [&] { return scara::compiler::verify::run_scara_verify(argc, argv, std::cout, std::cerr); },
      scara::compiler::cli::opencv_out_of_memory);
}
