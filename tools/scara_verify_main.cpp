// scara-verify: what the arm drew or followed against the program.
#include "compiler/cli/failure_exit_codes.hpp"
#include "compiler/verify/scara_verify.hpp"
#include "tools/tool_main.hpp"

int main(int argc, char** argv) {
  return scara::tools::tool_main("scara-verify", argc, argv, scara::compiler::verify::run_scara_verify,
                                 scara::compiler::cli::opencv_out_of_memory);
}
