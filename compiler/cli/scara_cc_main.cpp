#include <iostream>

#include "compiler/cli/failure_exit_codes.hpp"
#include "compiler/cli/scara_cc.hpp"
#include "formats/atomic_file.hpp"
#include "base/out_of_memory.hpp"
#include "base/exit_codes.hpp"

int main(int argc, char** argv) {
  scara::formats::guard_outputs();
  const int code = scara::run_guarded(
      "scara-cc", std::cerr, [&] { return scara::compiler::cli::run_scara_cc(argc, argv, std::cout, std::cerr); },
      scara::compiler::cli::opencv_out_of_memory);
  if (const auto error = scara::formats::flush_output(std::cout)) {
    std::cerr << "scara-cc: " << *error << "\n";
    return code <= scara::kExitDifferent ? scara::kExitOutput : code;  // a failure already said is kept
  }
  return code;
}
