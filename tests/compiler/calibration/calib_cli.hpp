#pragma once
// Running the real scara-calib (and the other tools) from a test: exit code and everything it printed.
#include <filesystem>
#include <string>

namespace scara::testing {

struct CliRun {
  int code = -1;
  std::string out;  //!< stdout and stderr together
};

//! scara-calib ARGS, its output kept in dir/log.txt.
CliRun run(const std::string& args, const std::filesystem::path& dir);
//! The same for another tool.
CliRun run_tool(const std::string& exe, const std::string& args, const std::filesystem::path& dir);

//! A fresh empty folder under the temporary directory, unique to this process.
std::filesystem::path temp_dir(const std::string& name);

}  // namespace scara::testing
