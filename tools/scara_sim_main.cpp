// scara-sim: a simulated servo chain on a pseudo-terminal.
#include "executor/sim/scara_sim.hpp"
#include "tools/tool_main.hpp"

int main(int argc, char** argv) {
  return scara::tools::tool_main("scara-sim", argc, argv, scara::executor::run_scara_sim, nullptr,
                                 scara::formats::StopSignals::tool_handles_them);
}
