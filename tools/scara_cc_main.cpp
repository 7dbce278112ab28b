// scara-cc, the compiler: PHOTO -> PART.jprog.
#include "compiler/cli/failure_exit_codes.hpp"
#include "compiler/cli/scara_cc.hpp"
#include "tools/tool_main.hpp"

int main(int argc, char** argv) {
  return scara::tools::tool_main("scara-cc", argc, argv, scara::compiler::cli::run_scara_cc,
                                 scara::compiler::cli::opencv_out_of_memory);
}
