#include <iostream>

#include "base/out_of_memory.hpp"
#include "executor/sim/scara_sim.hpp"
#include "formats/atomic_file.hpp"

int main(int argc, char** argv) {
  scara::formats::guard_outputs(scara::formats::StopSignals::tool_handles_them);
  return scara::run_guarded("scara-sim", std::cerr,
                            [&] { return scara::executor::run_scara_sim(argc, argv, std::cout, std::cerr); });
}
