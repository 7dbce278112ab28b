// Stalls with nothing wrong, at the CLI's default timeouts (3 failed reads, 3000 us turnaround),
// against the simulator over a real pty: the replies held back for several periods (a stalled
// tty worker or USB stack) and the executor's own process stopped (SIGSTOP) are ridden through;
// past --max-stall-ms they stop as a stall (exit 16), never as a silent servo; a servo that is
// really silent is still caught after exactly the failed-read limit.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "exec_checks.hpp"
#include "exec_fixture.hpp"
#include "exec_process.hpp"
#include "executor/dynamixel/bus.hpp"
#include "executor/dynamixel/control_table.hpp"
#include "executor/run/preflight.hpp"
#include "executor/dynamixel/protocol1.hpp"
#include "base/exit_codes.hpp"

namespace scara::executor {
namespace {

using namespace testing;

ExecuteOptions cli_defaults() {
  ExecuteOptions options;  // turnaround 3000 us, 3 failed reads, 250 ms stall limit
  options.realtime_priority = kTestRealtimePriority;
  return options;
}

SimRun run_with_defaults(const char* fault, const Arm& arm = kArmV1) {
  const robot::RobotDescription robot = sample_robot(arm.path);
  const formats::Program program = sample_program(robot);
  return run_on_sim(robot, program, with_faults(servos_at(robot, program.body.samples.front()), {fault}), cli_defaults(),
                    [](PtySimulator&) {}, /*test_allowances=*/false);
}

// The log entries at reads come in consecutive cycles: one SYNC_WRITE between each two.
void expect_consecutive_cycles(const std::vector<LoggedInstruction>& log, const std::vector<std::size_t>& reads) {
  for (std::size_t r = 1; r < reads.size(); ++r) {
    int sync_writes = 0;
    for (std::size_t n = reads[r - 1]; n < reads[r]; ++n)
      sync_writes += log[n].packet.code == static_cast<std::uint8_t>(Instruction::sync_write);
    EXPECT_EQ(sync_writes, 1) << "read " << r << " is not in the next cycle";
  }
}

// On both arms: Protocol 1.0 (one READ a cycle) and 2.0 (one SYNC_READ of every servo).
class ExecStallOnArm : public ::testing::TestWithParam<Arm> {};

TEST_P(ExecStallOnArm, RepliesHeldForEightPeriodsAreRiddenThrough) {
  const SimRun run = run_with_defaults("stall=1:0.5:80", GetParam());
  EXPECT_EQ(exit_code(run.outcome), kExitOk) << run.outcome.reason;
  EXPECT_EQ(run.outcome.samples_streamed, sample_program(sample_robot(GetParam().path)).body.samples.size());
  EXPECT_NE(run.outcome.summary.find("stalls ridden through"), std::string::npos) << run.outcome.summary;
  EXPECT_EQ(run.outcome.summary.find("bus silent 0 "), std::string::npos) << run.outcome.summary;
  expect_safe_writes(sample_robot(GetParam().path), run.log);
}

TEST_P(ExecStallOnArm, RepliesHeldPastTheLimitStopAsAStallNotASilentServo) {
  const SimRun run = run_with_defaults("stall=1:0.5:600", GetParam());
  EXPECT_EQ(exit_code(run.outcome), kExitStalled) << run.outcome.reason;
  EXPECT_NE(run.outcome.reason.find("no servo answered in time for"), std::string::npos) << run.outcome.reason;
  EXPECT_NE(run.outcome.reason.find("ridden through up to 250.0 ms"), std::string::npos) << run.outcome.reason;
  EXPECT_EQ(run.outcome.reason.find("stopped answering"), std::string::npos) << run.outcome.reason;
  expect_safe_writes(sample_robot(GetParam().path), run.log);
}

// Protocol 2.0: servo 3's unanswered SYNC_READs come in consecutive cycles, three of them.
TEST(ExecStall, ASilentProtocol2ServoIsCaughtAfterExactlyTheFailedReadLimit) {
  const SimRun run = run_with_defaults("silent=3:0.5", kArmV2);
  ASSERT_EQ(exit_code(run.outcome), kExitServoSilent) << run.outcome.reason;
  EXPECT_NE(run.outcome.reason.find("servo 3 (theta3) stopped answering (3 reads unanswered)"), std::string::npos)
      << run.outcome.reason;
  std::vector<std::size_t> reads;
  for (std::size_t n = 0; n < run.log.size(); ++n) {
    const Packet& p = run.log[n].packet;  // a SYNC_READ that lists servo 3 (the lift after the stop does not)
    // acted_t_s: a SYNC_READ read from the pty just before 0.5 s may reach the servo after it.
    if (run.log[n].acted_t_s >= 0.5 && p.code == static_cast<std::uint8_t>(protocol2::Instruction::sync_read) &&
        std::find(p.parameters.begin() + 4, p.parameters.end(), 3) != p.parameters.end())
      reads.push_back(n);
  }
  ASSERT_EQ(reads.size(), 3u);
  expect_consecutive_cycles(run.log, reads);
}

INSTANTIATE_TEST_SUITE_P(Arms, ExecStallOnArm, ::testing::Values(kArmV1, kArmV2),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(ExecStall, ASilentServoIsStillCaughtAfterExactlyTheFailedReadLimit) {
  const SimRun run = run_with_defaults("silent=3:0.5");
  ASSERT_EQ(exit_code(run.outcome), kExitServoSilent) << run.outcome.reason;
  EXPECT_NE(run.outcome.reason.find("servo 3 (theta3) stopped answering (3 reads unanswered)"), std::string::npos)
      << run.outcome.reason;
  // Its unanswered READs come in consecutive cycles (one SYNC_WRITE between each), three of them,
  // and the stream stops in the third cycle: no further goal is streamed to it afterwards.
  std::vector<std::size_t> reads;
  for (std::size_t n = 0; n < run.log.size(); ++n) {
    const Packet& p = run.log[n].packet;
    if (run.log[n].acted_t_s >= 0.5 && p.id == 3 && p.code == static_cast<std::uint8_t>(Instruction::read)) reads.push_back(n);
  }
  ASSERT_EQ(reads.size(), 3u);
  expect_consecutive_cycles(run.log, reads);
}

// Protocol 1.0 replies carry no sequence number: after a READ of voltage and temperature timed
// out (its reply held back), the next 2-byte READ of the same servo must get its own reply, not
// the late one that arrives first (which once read as "present position 9080" in pre-flight).
TEST(ExecStall, ALateReplyIsNeverTakenForTheNextReadsAnswer) {
  const robot::RobotDescription robot = sample_robot();
  std::vector<SimServoSpec> servos = with_faults(sim_servos_for(robot), {"stall=2:0.3:50", "position=2:1234"});
  PtySimOptions sim_options;
  sim_options.baud_rate = robot.bus.baud_rate;
  auto sim = PtySimulator::start(servos, sim_options);
  ASSERT_TRUE(sim) << sim.error();
  auto port = SerialPort::open((*sim)->device_path(), robot.bus.baud_rate);
  ASSERT_TRUE(port) << port.error().describe();
  Bus bus(*port, ReplyTiming{robot.bus.baud_rate, 500, 3000});
  while ((*sim)->now_s() < 0.3) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  const auto held = bus.read(2, reg::kPresentVoltage, 2);  // answered, but held back 50 ms
  ASSERT_FALSE(held);
  EXPECT_EQ(held.error().kind, BusFailure::Kind::timeout);
  // Still held: both replies come when the stall ends, the late one first.
  while ((*sim)->now_s() < 0.33) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  bus.set_turnaround_us(60000);
  const auto position = bus.read(2, reg::kPresentPosition, 2);
  ASSERT_TRUE(position) << position.error().describe();
  EXPECT_EQ(make_word(position->data[0], position->data[1]), 1234);
  EXPECT_EQ(bus.late_replies(2), 1u);
  (*sim)->stop();
}

// Protocol 2.0: after a SYNC_READ whose statuses were all held back, a READ of the first listed
// servo gets its own reply, not the SYNC_READ's late one that arrives first.
TEST(ExecStall, ALateSyncReadReplyIsNeverTakenForTheNextReadsAnswer) {
  const robot::RobotDescription robot = sample_robot(kArmV2.path);
  std::vector<SimServoSpec> servos = with_faults(sim_servos_for(robot), {"stall=2:0.3:50", "position=2:1234"});
  PtySimOptions sim_options;
  sim_options.baud_rate = robot.bus.baud_rate;
  auto sim = PtySimulator::start(servos, sim_options);
  ASSERT_TRUE(sim) << sim.error();
  auto port = SerialPort::open((*sim)->device_path(), robot.bus.baud_rate);
  ASSERT_TRUE(port) << port.error().describe();
  Bus bus(*port, ReplyTiming{robot.bus.baud_rate, 500, 3000}, robot.bus.protocol);
  while ((*sim)->now_s() < 0.3) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  const std::array<std::uint8_t, 2> ids{2, 3};
  // Present Velocity: 4 bytes like the position, 0 at rest; answered, but held back 50 ms.
  const auto held = bus.sync_read(reg2::kPresentVelocity, 4, ids);
  ASSERT_EQ(held.size(), 2u);
  for (const auto& r : held) {
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().kind, BusFailure::Kind::timeout);
  }
  while ((*sim)->now_s() < 0.33) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  bus.set_turnaround_us(60000);
  const auto position = bus.read(2, reg2::kPresentPosition, reg2::kPositionBytes);
  ASSERT_TRUE(position) << position.error().describe();
  ASSERT_EQ(position->data.size(), 4u);
  EXPECT_EQ(decode_position(robot.joints[1].servo, position->data), 1234);
  EXPECT_EQ(bus.late_replies(2), 1u);
  (*sim)->stop();
}

// The executor's own process stopped and continued: a real host stall.
Result exec_stopped_for(int stop_ms, const std::string& name) {
  const std::string sim_out = temp(name + "-sim.out"), sim_err = temp(name + "-sim.err");
  const auto [sim, device] = start_scara_sim({"--fault", "position=1:8192"}, sim_out, sim_err);
  const std::string out = temp(name + ".out"), err = temp(name + ".err");
  const pid_t exec = spawn({SCARA_EXEC_PATH, write_program(name + ".jprog"), "--robot", kRobotPath, "--port", device,
                            "--approach-fraction", "1"},
                           out, err);
  std::this_thread::sleep_for(std::chrono::milliseconds(900));  // pre-flight, approach, into the program
  kill(exec, SIGSTOP);
  std::this_thread::sleep_for(std::chrono::milliseconds(stop_ms));
  kill(exec, SIGCONT);
  Result r = wait_for(exec, out, err);
  kill(sim, SIGTERM);
  wait_for(sim, sim_out, sim_err);
  return r;
}

TEST(ExecStall, AHostStallOfSeveralPeriodsIsRiddenThroughAndReported) {
  const Result r = exec_stopped_for(80, "host80");
  EXPECT_EQ(r.exit_code, kExitOk) << r.err;
  EXPECT_NE(r.out.find("stalls ridden through: host "), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("stalls ridden through: host 0 "), std::string::npos) << r.out;
  // The timeline moved by the stall: no servo was left behind (the revolute joints' limit is 5 deg).
  for (const char* joint : {"theta2", "theta3", "theta4"}) {
    const auto at = r.out.find(std::string("max following error ") + joint);
    ASSERT_NE(at, std::string::npos) << r.out;
    const double deg = std::stod(r.out.substr(at + std::string("max following error ").size() + std::string(joint).size()));
    EXPECT_LT(deg, 0.25 * 5.0) << joint << ": " << r.out;
  }
}

TEST(ExecStall, AHostStallPastTheLimitStopsSayingSo) {
  const Result r = exec_stopped_for(600, "host600");
  EXPECT_EQ(r.exit_code, kExitStalled) << r.err;
  EXPECT_NE(r.err.find("the host stalled for"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("stopped answering"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("arm held"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace scara::executor
