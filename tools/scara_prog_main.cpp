// scara-prog: review, diff and plot programs.
#include "compiler/cli/scara_prog.hpp"
#include "tools/tool_main.hpp"

int main(int argc, char** argv) {
  return scara::tools::tool_main("scara-prog", argc, argv, scara::compiler::cli::run_scara_prog);
}
