#include "tools/tool_main.hpp"

#include <iostream>

#include "base/exit_codes.hpp"

namespace scara::tools {

int tool_main(std::string_view tool, int argc, char** argv, RunTool run, OutOfMemoryReader more,
              formats::StopSignals stops) {
  formats::guard_outputs(stops);
  const int code = run_guarded(tool, std::cerr, [&] { return run(argc, argv, std::cout, std::cerr); }, more);
  if (const auto error = formats::flush_output(std::cout)) {
    std::cerr << tool << ": " << *error << "\n";
    return code <= kExitDifferent ? kExitOutput : code;  // a failure already said is kept
  }
  return code;
}

}  // namespace scara::tools
