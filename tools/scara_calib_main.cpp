// scara-calib: the camera's mapping (and the arm's geometry) from marks, a target, points or chessboards.
#include "compiler/cli/failure_exit_codes.hpp"
#include "compiler/cli/scara_calib.hpp"
#include "tools/tool_main.hpp"

int main(int argc, char** argv) {
  return scara::tools::tool_main("scara-calib", argc, argv, scara::compiler::cli::run_scara_calib,
                                 scara::compiler::cli::opencv_out_of_memory);
}
