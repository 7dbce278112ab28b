#include <iostream>

#include "compiler/cli/scara_calib.hpp"
#include "formats/atomic_file.hpp"

int main(int argc, char** argv) {
  scara::formats::guard_outputs();
  return scara::compiler::cli::run_scara_calib(argc, argv, std::cout, std::cerr);
}
