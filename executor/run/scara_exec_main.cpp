#include <iostream>

#include "base/out_of_memory.hpp"
#include "executor/run/scara_exec.hpp"
#include "formats/atomic_file.hpp"

int main(int argc, char** argv) {
  // A log write past `ulimit -f` fails like a full disk; the stop signals are this tool's own.
  scara::formats::guard_outputs(scara::formats::StopSignals::tool_handles_them);
  return scara::run_guarded("scara-exec", std::cerr,
                            [&] { return scara::executor::run_scara_exec(argc, argv, std::cout, std::cerr); });
}
