#pragma once
// Every tool's main, the same few steps: outputs guarded, the run framed against out of memory and
// exceptions, and a standard output that cannot be written is a failure (exit 7).
#include <iosfwd>
#include <string_view>

#include "base/out_of_memory.hpp"
#include "formats/atomic_file.hpp"

namespace scara::tools {

//! A tool's whole work: its command line in, its exit code out (base/exit_codes.hpp).
using RunTool = int (*)(int argc, const char* const* argv, std::ostream& out, std::ostream& err);

//! Runs `run` on the process's arguments and streams. `more` recognises another library's
//! out-of-memory exception; `stops` is how SIGINT, SIGTERM and SIGHUP are taken.
int tool_main(std::string_view tool, int argc, char** argv, RunTool run, OutOfMemoryReader more = nullptr,
              formats::StopSignals stops = formats::StopSignals::remove_temporaries);

}  // namespace scara::tools
