#pragma once
// The executor's binaries as processes: spawn with stdout/stderr to files, wait, read back;
// scara-sim started and its pty path read from its first line.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "exec_fixture.hpp"
#include "formats/jprog.hpp"

extern char** environ;

namespace scara::executor::testing {

inline const std::string kRobotPath = SCARA_SAMPLES_DIR "/robot/scara.yaml";

struct Result {
  int exit_code = -1;
  std::string out, err;
};

inline std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Per-test, per-process names: ctest runs tests in parallel processes (and other checkouts may run
// the same tests) sharing the temp directory.
inline std::string temp(const std::string& name) {
  std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  std::replace(test.begin(), test.end(), '/', '_');  // parameterised tests are named "Name/param"
  return ::testing::TempDir() + "exec_" + std::to_string(::getpid()) + "_" + test + "_" + name;
}

// A spawned CLI's stdin: the test's own, /dev/null, or a file descriptor such as a pty slave.
inline constexpr int kInheritStdin = -2;
inline constexpr int kNullStdin = -1;

inline pid_t spawn(const std::vector<std::string>& args, const std::string& out, const std::string& err,
                   int stdin_fd = kInheritStdin) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (stdin_fd >= 0) posix_spawn_file_actions_adddup2(&actions, stdin_fd, STDIN_FILENO);
  else if (stdin_fd == kNullStdin) posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = -1;
  if (posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ) != 0) pid = -1;
  posix_spawn_file_actions_destroy(&actions);
  return pid;
}

inline Result wait_for(pid_t pid, const std::string& out, const std::string& err) {
  Result r;
  int status = 0;
  waitpid(pid, &status, 0);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

inline Result run(std::vector<std::string> args) {
  const std::string out = temp("stdout.txt"), err = temp("stderr.txt");
  return wait_for(spawn(args, out, err), out, err);
}

// Starts scara-sim with extra arguments and returns its pid and pty path.
inline std::pair<pid_t, std::string> start_scara_sim(const std::vector<std::string>& extra, const std::string& out,
                                              const std::string& err, const std::string& robot_path = kRobotPath) {
  std::vector<std::string> args{SCARA_SIM_PATH, "--robot", robot_path};
  args.insert(args.end(), extra.begin(), extra.end());
  const pid_t pid = spawn(args, out, err);
  std::string device;
  for (int i = 0; pid > 0 && i < 100 && device.empty(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    const std::string text = slurp(out);
    if (text.find('\n') != std::string::npos) device = text.substr(0, text.find('\n'));
  }
  return {pid, device};
}

//! The sample program written as a JPROG file.
inline std::string write_program(const std::string& name) {
  const robot::RobotDescription robot = sample_robot();
  auto text = formats::write_jprog(sample_program(robot));
  if (!text) throw std::runtime_error(text.error().describe());
  const std::string path = temp(name);
  std::ofstream(path) << *text;
  return path;
}

}  // namespace scara::executor::testing
