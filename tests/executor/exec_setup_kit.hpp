#pragma once
// Shared by the `scara-exec setup` tests (exec_setup_test.cpp, exec_setup2_test.cpp): the
// simulator on a pty, the CLI run with stdin from /dev/null or a terminal, the instruction log.
#include <gtest/gtest.h>
#include <poll.h>
#include <pty.h>

#include <chrono>
#include <thread>

#include "exec_fixture.hpp"
#include "exec_process.hpp"

namespace scara::executor::testing {

using namespace std::chrono_literals;

inline std::unique_ptr<PtySimulator> start_sim(std::vector<SimServoSpec> servos) {
  PtySimOptions o;
  o.baud_rate = 1000000;
  o.realtime_priority = kTestRealtimePriority + 1;
  auto sim = PtySimulator::start(std::move(servos), o);
  if (!sim) throw std::runtime_error(sim.error());
  return std::move(*sim);
}

inline Result run_setup(const std::vector<std::string>& args) {
  const std::string out = temp("setup_out.txt"), err = temp("setup_err.txt");
  return wait_for(spawn(args, out, err, kNullStdin), out, err);
}

// Whether the log holds an instruction other than PING and READ (from index from on).
inline bool wrote_anything(const std::vector<LoggedInstruction>& log, std::size_t from = 0) {
  for (std::size_t i = from; i < log.size(); ++i) {
    const auto code = static_cast<Instruction>(log[i].packet.code);
    if (code != Instruction::ping && code != Instruction::read) return true;
  }
  return false;
}

// Runs the CLI (args) on a terminal: answers each prompt with on_prompt(text seen so far), which
// may (dis)connect servos first, then Enter; returns the result.
template <class OnPrompt>
Result run_on_terminal(const std::vector<std::string>& args, OnPrompt on_prompt, int max_prompts) {
  int master = -1, slave = -1;
  if (openpty(&master, &slave, nullptr, nullptr, nullptr) != 0) throw std::runtime_error("openpty");
  const std::string out = temp("tty_out.txt"), err = temp("tty_err.txt");
  const pid_t pid = spawn(args, out, err, slave);
  std::size_t seen = 0;
  int prompts = 0;
  int status = 0;
  const auto give_up = std::chrono::steady_clock::now() + 120s;
  bool exited = false;
  while (!(exited = waitpid(pid, &status, WNOHANG) == pid) && std::chrono::steady_clock::now() < give_up) {
    std::this_thread::sleep_for(20ms);
    const std::string text = slurp(out);
    std::size_t at = std::string::npos;
    for (const char* prompt : {"[y/N] ", "(q to stop): "})
      if (const std::size_t p = text.rfind(prompt); p != std::string::npos && (at == std::string::npos || p > at)) at = p;
    if (at == std::string::npos || at < seen) continue;
    seen = at + 1;
    if (++prompts > max_prompts) {
      ADD_FAILURE() << "more than " << max_prompts << " prompts: " << text;
      break;
    }
    const std::string answer = on_prompt(text.substr(0, at)) + "\n";
    EXPECT_EQ(::write(master, answer.data(), answer.size()), static_cast<ssize_t>(answer.size()));
  }
  if (!exited) {
    kill(pid, SIGKILL);
    waitpid(pid, &status, 0);
  }
  Result r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = slurp(out);
  r.err = slurp(err);
  ::close(master);
  ::close(slave);
  return r;
}

}  // namespace scara::executor::testing
