#pragma once
// Shared by the `scara-exec setup` tests (exec_setup_test.cpp, exec_setup_protocol2_test.cpp): the
// simulator on a pty, the CLI run with stdin from /dev/null or a terminal, the instruction log.
#include <gtest/gtest.h>
#include <poll.h>
#include <pty.h>

#include <chrono>
#include <map>
#include <thread>

#include "exec_fixture.hpp"
#include "exec_process.hpp"
#include "base/exit_codes.hpp"
#include "robot/joints.hpp"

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

// Answers `scara-exec setup`'s prompts as a person who sets the servos up one at a time: yes to
// doing so; at "Connect ONLY J's servo" the servos of wrong_first[J] in turn, then J's alone;
// every servo at "Connect every servo".
class OneAtATimePerson {
 public:
  OneAtATimePerson(PtySimulator& sim, std::map<std::size_t, std::vector<std::vector<std::size_t>>> wrong_first)
      : sim_(sim), wrong_first_(std::move(wrong_first)) {}

  std::string operator()(const std::string& text) {
    // The answer to a prompt is not echoed into the output, so the next prompt ends the same line.
    const std::string last = text.substr(text.rfind('\n') + 1);
    for (std::size_t k = 0; k < robot::kJointCount; ++k) {
      if (last.find("Connect ONLY " + std::string(robot::kJointNames[k]) + "'s servo") == std::string::npos) continue;
      const std::vector<std::vector<std::size_t>>& wrong = wrong_first_[k];
      const std::size_t n = asked_[k]++;
      if (n < wrong.size()) sim_.connect_only(wrong[n]);
      else sim_.connect_only(std::vector<std::size_t>{k});
      return "";
    }
    if (last.find("Set up the servos one at a time") != std::string::npos) return "y";
    if (last.find("Connect every servo") != std::string::npos) {
      sim_.connect_only(std::vector<std::size_t>{0, 1, 2, 3});
      return "";
    }
    ADD_FAILURE() << "unexpected prompt: " << last;
    return "q";
  }

 private:
  PtySimulator& sim_;
  std::map<std::size_t, std::vector<std::vector<std::size_t>>> wrong_first_;
  std::map<std::size_t, std::size_t> asked_;
};

// A second run with the same arguments finds nothing to change and writes nothing.
inline void expect_second_run_changes_nothing(const PtySimulator& sim, const std::vector<std::string>& args) {
  const std::size_t before = sim.instructions().size();
  const Result again = run_setup(args);
  ASSERT_EQ(again.exit_code, scara::kExitOk) << again.err << again.out;
  EXPECT_NE(again.out.find("the chain matches the description: nothing to change"), std::string::npos) << again.out;
  EXPECT_FALSE(wrote_anything(sim.instructions(), before));
}

}  // namespace scara::executor::testing
