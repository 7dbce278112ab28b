#include "calib_cli.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>

#include "formats/atomic_file.hpp"

namespace scara::testing {

namespace fs = std::filesystem;

CliRun run(const std::string& args, const fs::path& dir) { return run_tool(SCARA_CALIB_EXE, args, dir); }

CliRun run_tool(const std::string& exe, const std::string& args, const fs::path& dir) {
  const fs::path log = dir / "log.txt";
  const std::string command = exe + " " + args + " > " + log.string() + " 2>&1";
  const int status = std::system(command.c_str());
  CliRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = formats::read_file(log.string()).value_or("");
  return r;
}

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("scara-marks-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

}  // namespace scara::testing
