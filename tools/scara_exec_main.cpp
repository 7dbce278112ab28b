// scara-exec: pre-flight, approach and stream a program to the servos; `setup` configures them.
#include "executor/cli/scara_exec.hpp"
#include "tools/tool_main.hpp"

int main(int argc, char** argv) {
  // The stop signals are this tool's own: a controlled stop, the pen lifted.
  return scara::tools::tool_main("scara-exec", argc, argv, scara::executor::run_scara_exec, nullptr,
                                 scara::formats::StopSignals::tool_handles_them);
}
