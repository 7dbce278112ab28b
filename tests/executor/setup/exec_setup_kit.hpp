#pragma once
// Shared by the `scara-exec setup` tests (exec_setup_cli_test.cpp over both protocols,
// exec_setup_test.cpp, exec_setup_protocol2_test.cpp): the simulator on a pty, the CLI run with
// stdin from /dev/null or a terminal, the instruction log, the checks of a set-up chain.
#include <gtest/gtest.h>
#include <poll.h>
#include <pty.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <thread>

#include "exec_fixture.hpp"
#include "exec_process.hpp"
#include "base/exit_codes.hpp"
#include "executor/dynamixel/control_table.hpp"
#include "executor/run/preflight.hpp"
#include "formats/jprog.hpp"
#include "robot/joints.hpp"

namespace scara::executor::testing {

using namespace std::chrono_literals;

//! The scan's waits in the tests, as neither the default 508 us plus turnaround per PING (5508
//! here) nor the broadcast's 3 ms per ID is what a test checks (the defaults run in
//! SetupCli.AServoNotInTheDescriptionIsListedAndLeftAlone). A 1.0 PING (--ping-wait-us) waits
//! for a Return Delay Time of 500 us (the factory's) and a pty's latency on a loaded machine: a
//! reply after it costs a patient pass of about 10 s (beside a CPU hog, 3000 us gave 2 in 12
//! factory-chain scans, 4000 us none in 16). The broadcast (--broadcast-slot-us) has one
//! deadline for all its statuses, which the simulator sends at once in ID order.
inline constexpr int kTestPingWaitUs = 4000;
inline constexpr int kTestBroadcastSlotUs = 500;

//! `scara-exec setup` on the pty of sim with the description robot_path, the test allowances
//! (the scan's waits unless extra gives one) and two rates (every servo the tests make is at one
//! of them), then extra.
inline std::vector<std::string> setup_args(const std::string& robot_path, const PtySimulator& sim,
                                           const std::vector<std::string>& extra, const std::string& rates = "57600,1000000") {
  std::vector<std::string> args{SCARA_EXEC_PATH, "setup", "--robot", robot_path, "--port", sim.device_path(),
                                "--baud-rates", rates, "--turnaround-us", std::to_string(kTestTurnaroundUs)};
  for (const auto& [option, us] : {std::pair{"--ping-wait-us", kTestPingWaitUs}, std::pair{"--broadcast-slot-us", kTestBroadcastSlotUs}})
    if (std::find(extra.begin(), extra.end(), option) == extra.end()) args.insert(args.end(), {option, std::to_string(us)});
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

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

// Nothing moved: no goal, no torque, no speed or profile ever written.
inline void expect_nothing_moved(const PtySimulator& sim, robot::Protocol protocol) {
  const std::vector<LoggedInstruction> log = sim.instructions();
  EXPECT_TRUE(goals_written(log).empty());
  const std::vector<std::uint16_t> never = protocol == robot::Protocol::v1
                                               ? std::vector<std::uint16_t>{reg::kTorqueEnable, reg::kMovingSpeed}
                                               : std::vector<std::uint16_t>{reg2::kTorqueEnable, reg2::kGoalPosition, reg2::kProfileVelocity};
  for (const std::uint16_t address : never) EXPECT_FALSE(wrote_address(log, address)) << "address " << address;
}

// The chain passes scara-exec's pre-flight (reads only) with a program for the description:
// 1.0 the sample program, 2.0 the golden compiled for scara-x.yaml.
inline void expect_preflight_passes(const PtySimulator& sim, const std::string& robot_path) {
  const robot::RobotDescription robot = sample_robot(robot_path.c_str());
  formats::Program program;
  if (robot.bus.protocol == robot::Protocol::v2) {
    auto golden = formats::load_jprog(SCARA_SAMPLES_DIR "/golden/part-with-hole-x.jprog");
    ASSERT_TRUE(golden) << golden.error().describe();
    program = std::move(*golden);
  } else {
    program = sample_program(robot);
  }
  auto port = SerialPort::open(sim.device_path(), robot.bus.baud_rate);
  ASSERT_TRUE(port);
  Bus bus(*port, {robot.bus.baud_rate, 0, kTestTurnaroundUs}, robot.bus.protocol);
  auto report = check_servos(bus, robot, program.body);
  EXPECT_TRUE(report) << (report ? "" : report.error().message);
}

// A register of servo k (chain order) as the servo holds it; the 4-byte ones are signed.
inline std::int64_t reg_of(PtySimulator& sim, robot::Protocol protocol, std::size_t k, std::uint16_t address, std::uint16_t size) {
  std::vector<std::uint8_t> bytes;
  if (protocol == robot::Protocol::v1)
    sim.with_chain([&](Protocol1SimChain& chain) {
      return chain.servos()[k].read(static_cast<std::uint8_t>(address), static_cast<std::uint8_t>(size), bytes);
    });
  else
    sim.with_chain([&](Protocol2SimChain& chain) { return chain.servos()[k].read(address, size, bytes); });
  if (bytes.size() != size) throw std::runtime_error("register out of the control table");
  std::uint32_t raw = 0;
  for (std::size_t i = size; i-- > 0;) raw = (raw << 8) | bytes[i];
  return size == 4 ? static_cast<std::int64_t>(static_cast<std::int32_t>(raw)) : static_cast<std::int64_t>(raw);
}

// Writes one byte into servo k's control table behind the bus's back (as a person with another tool would).
inline void poke(PtySimulator& sim, robot::Protocol protocol, std::size_t k, std::uint16_t address, std::uint8_t value) {
  if (protocol == robot::Protocol::v1)
    sim.with_chain([&](Protocol1SimChain& chain) { return chain.servos()[k].write(static_cast<std::uint8_t>(address), std::span(&value, 1)); });
  else
    sim.with_chain([&](Protocol2SimChain& chain) { return chain.servos()[k].write(address, std::span(&value, 1)); });
}

// A second run with the same arguments finds nothing to change and writes nothing.
inline void expect_second_run_changes_nothing(const PtySimulator& sim, const std::vector<std::string>& args) {
  const std::size_t before = sim.instructions().size();
  const Result again = run_setup(args);
  ASSERT_EQ(again.exit_code, scara::kExitOk) << again.err << again.out;
  EXPECT_NE(again.out.find("the chain matches the description: nothing to change"), std::string::npos) << again.out;
  EXPECT_FALSE(wrote_anything(sim.instructions(), before));
}

}  // namespace scara::executor::testing
