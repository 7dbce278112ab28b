// scara-exec's run against the simulator over a real pty: a full program, resume, Ctrl-C.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <map>
#include <thread>

#include "exec_checks.hpp"
#include "run_log_rows.hpp"
#include "exec_fixture.hpp"
#include "exec_process.hpp"
#include "executor/dynamixel/control_table.hpp"
#include "base/exit_codes.hpp"

namespace scara::executor {
namespace {

using namespace testing;

// The goals one servo received, in order.
std::vector<std::int32_t> goals_of(const std::vector<LoggedInstruction>& log, int id) {
  std::vector<std::int32_t> out;
  for (const LoggedGoal& g : goals_written(log))
    if (g.id == id) out.push_back(g.goal_tick);
  return out;
}

class ExecStreamOnArm : public ::testing::TestWithParam<Arm> {};

TEST_P(ExecStreamOnArm, FullProgramArrivesInOrderAndEndsAtTheLastSample) {
  const robot::RobotDescription robot = sample_robot(GetParam().path);
  const formats::Program program = sample_program(robot);
  const std::string csv = temp("full.csv");
  ExecuteOptions options;
  options.log_path = csv;
  const SimRun run = run_on_sim(robot, program, servos_at(robot, program.body.samples.front()), options);
  ASSERT_EQ(exit_code(run.outcome), kExitOk) << run.outcome.reason;
  EXPECT_EQ(run.outcome.samples_streamed, program.body.samples.size());
  expect_safe_writes(robot, run.log);
  const std::size_t n = program.body.samples.size();
  // The CSV has a header and one row per cycle: every sample in order, none skipped; a sample
  // sent again after a wait (a host stall here would do it, catch_up.hpp) repeats its row.
  std::vector<LogRow> rows;
  for (const LogRow& r : read_log(csv))
    if (r.phase == "program") rows.push_back(r);
  expect_samples_in_order(program, rows);
  ASSERT_GE(rows.size(), n);
  for (std::size_t k = 0; k < robot.joints.size(); ++k) {
    const std::vector<std::int32_t> goals = goals_of(run.log, robot.joints[k].servo.id);
    ASSERT_GE(goals.size(), rows.size());
    // The servos received the program's goals last, one cycle per row, in the rows' order.
    for (std::size_t r = 0; r < rows.size(); ++r)
      ASSERT_EQ(goals[goals.size() - rows.size() + r], program.body.samples[rows[r].sample].goal_tick[k]) << "joint " << k << " row " << r;
    // The run ends when the last sample is sent; the servo is then within its following-error limit.
    const double limit_ticks = robot.joints[k].limits.following_error / robot::joint_units_per_tick(robot.joints[k]);
    EXPECT_NEAR(run.final_position_tick[k], program.body.samples.back().goal_tick[k], limit_ticks) << "joint " << k;
  }
  // Torque was enabled once per servo, after pre-flight.
  EXPECT_TRUE(wrote_address(run.log, motion_registers(robot.bus.protocol).torque_enable));
  EXPECT_NE(run.outcome.summary.find("max following error theta2"), std::string::npos);
}

INSTANTIATE_TEST_SUITE_P(Arms, ExecStreamOnArm, ::testing::Values(kArmV1, kArmV2),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(ExecStream, ApproachLiftsFirstThenTravelsThenLowers) {
  const robot::RobotDescription robot = sample_robot();
  const formats::Program program = sample_program(robot);
  // Start away from the first sample: d1 lower, theta2 elsewhere.
  robot::ProgramSample start = program.body.samples.front();
  start.goal_tick[0] = static_cast<std::int32_t>(robot::joint_to_tick(robot.joints[0], 9.5).tick);
  start.goal_tick[1] = static_cast<std::int32_t>(robot::joint_to_tick(robot.joints[1], 5 * kDeg).tick);
  ExecuteOptions options;
  options.approach_fraction = 1.0;
  const SimRun run = run_on_sim(robot, program, servos_at(robot, start), options);
  ASSERT_EQ(exit_code(run.outcome), kExitOk) << run.outcome.reason;
  expect_safe_writes(robot, run.log);
  const std::vector<std::int32_t> d1 = goals_of(run.log, robot.joints[0].servo.id);
  const std::vector<std::int32_t> t2 = goals_of(run.log, robot.joints[1].servo.id);
  ASSERT_EQ(d1.size(), t2.size());
  const std::int32_t lift_tick = static_cast<std::int32_t>(robot::joint_to_tick(robot.joints[0], 10.0).tick);
  // theta2 moves only while d1 is at the travel height; d1 never jumps more than a period allows.
  const double max_step = robot.joints[0].limits.velocity * 0.01 / robot::joint_units_per_tick(robot.joints[0]) + 1;
  const std::size_t approach_end = d1.size() - program.body.samples.size();
  ASSERT_GT(approach_end, 10u);
  EXPECT_EQ(d1[approach_end - 1], program.body.samples.front().goal_tick[0]);
  for (std::size_t i = 1; i < d1.size(); ++i) {
    if (i < approach_end && t2[i] != t2[i - 1]) {
      EXPECT_EQ(d1[i], lift_tick) << "theta2 moved with the pen down at write " << i;
    }
    EXPECT_LE(std::abs(d1[i] - d1[i - 1]), max_step) << "d1 jumped at write " << i;
  }
}

// The first rest sample after `from` (see is_rest_sample), or 0.
std::size_t rest_sample_after(const robot::SampledProgram& program, std::size_t from) {
  for (std::size_t i = from; i < program.samples.size(); ++i)
    if (i > 0 && program.samples[i].goal_tick == program.samples[i - 1].goal_tick) return i;
  return 0;
}

TEST(ExecStream, LowBaudRateStreamsTheWholeProgram) {
  // At 38400 bps this cycle's SYNC_WRITE (28 bytes, 7.3 ms) is still on the wire when the READ
  // is written: its reply comes 12 ms after write() returns, past a timeout that would start
  // there (9.7 ms with the tests' turnaround). The timeout starts when the queue has left the wire.
  robot::RobotDescription robot = sample_robot();
  robot.bus.baud_rate = 38400;
  const formats::Program program = sample_program(robot, 0.6, 0.02);
  const std::string csv = temp("low_baud.csv");
  ExecuteOptions options;
  options.log_path = csv;
  const SimRun run = run_on_sim(robot, program, servos_at(robot, program.body.samples.front()), options);
  ASSERT_EQ(exit_code(run.outcome), kExitOk) << run.outcome.reason;
  EXPECT_EQ(run.outcome.samples_streamed, program.body.samples.size());
  expect_safe_writes(robot, run.log);
  // Not one timeout after another: a failed read is retried next cycle, so a stop alone would
  // not show reads lost to a short timeout. A row with no present position is an unanswered read.
  const std::vector<LogRow> log = read_log(csv);
  const std::size_t rows = log.size();
  std::size_t unanswered = 0;
  for (const LogRow& r : log)
    unanswered += std::all_of(r.present.begin(), r.present.end(), [](const std::string& p) { return p.empty(); });
  EXPECT_GT(rows, program.body.samples.size() - 1);
  EXPECT_LT(unanswered * 20, rows) << unanswered << " of " << rows << " reads unanswered (a stalled test machine may lose one)";
}

TEST(ExecStream, ResumeStartsAtTheRequestedRestSample) {
  const robot::RobotDescription robot = sample_robot();
  const formats::Program program = sample_program(robot);
  ExecuteOptions options;
  options.from_sample = rest_sample_after(program.body, program.body.samples.size() / 3);
  ASSERT_GT(options.from_sample, program.body.samples.size() / 3);
  ASSERT_LT(options.from_sample, program.body.samples.size() * 2 / 3) << "B, where the legs meet, is at rest";
  options.approach_fraction = 1.0;
  const SimRun run = run_on_sim(robot, program, servos_at(robot, program.body.samples.front()), options);
  ASSERT_EQ(exit_code(run.outcome), kExitOk) << run.outcome.reason;
  EXPECT_EQ(run.outcome.samples_streamed, program.body.samples.size() - options.from_sample);
  expect_safe_writes(robot, run.log);
  const std::size_t n = program.body.samples.size() - options.from_sample;
  const std::vector<std::int32_t> goals = goals_of(run.log, robot.joints[1].servo.id);
  for (std::size_t i = 0; i < n; ++i)
    ASSERT_EQ(goals[goals.size() - n + i], program.body.samples[options.from_sample + i].goal_tick[1]);
}

TEST(ExecStream, ResumeInMotionIsRefusedNamingTheNearestRestSamples) {
  const robot::RobotDescription robot = sample_robot();
  const formats::Program program = sample_program(robot);
  const std::size_t rest = rest_sample_after(program.body, program.body.samples.size() / 3);
  ExecuteOptions options;
  options.from_sample = program.body.samples.size() / 4;  // mid-trapezoid of the first leg
  ASSERT_NE(program.body.samples[options.from_sample].goal_tick, program.body.samples[options.from_sample - 1].goal_tick);
  const SimRun run = run_on_sim(robot, program, servos_at(robot, program.body.samples.front()), options);
  EXPECT_EQ(exit_code(run.outcome), kExitValidation) << run.outcome.reason;
  EXPECT_NE(run.outcome.reason.find("is in motion"), std::string::npos) << run.outcome.reason;
  EXPECT_NE(run.outcome.reason.find(", nearest later " + std::to_string(rest)), std::string::npos) << run.outcome.reason;
  EXPECT_TRUE(run.log.empty()) << "refused before the bus";
}

std::atomic<bool> g_interrupted{false};
void on_sigint(int) { g_interrupted = true; }

TEST(ExecStream, SigintHoldsTheArmWithinTwoPeriods) {
  const robot::RobotDescription robot = sample_robot();
  const formats::Program program = sample_program(robot);
  struct sigaction action {};
  action.sa_handler = on_sigint;
  sigemptyset(&action.sa_mask);
  struct sigaction previous {};
  sigaction(SIGINT, &action, &previous);
  g_interrupted = false;
  ExecuteOptions options;
  options.stop_requested = &g_interrupted;
  double signal_t_s = 0;
  const SimRun run = run_on_sim(robot, program, servos_at(robot, program.body.samples.front()), options,
                                [&](PtySimulator& sim) {
                                  std::this_thread::sleep_for(std::chrono::milliseconds(500));
                                  signal_t_s = sim.now_s();
                                  kill(getpid(), SIGINT);
                                });
  sigaction(SIGINT, &previous, nullptr);
  EXPECT_EQ(exit_code(run.outcome), kExitInterrupted) << run.outcome.reason;
  EXPECT_NE(run.outcome.reason.find("arm held"), std::string::npos) << run.outcome.reason;
  EXPECT_LT(run.outcome.samples_streamed, program.body.samples.size());
  expect_safe_writes(robot, run.log);
  // After two periods every theta2 goal is the same held value, at the servo's final position.
  const int id = robot.joints[1].servo.id;
  std::vector<std::int32_t> late;
  for (const LoggedGoal& g : goals_written(run.log))
    if (g.id == id && g.t_s > signal_t_s + 2 * program.body.period_s) late.push_back(g.goal_tick);
  ASSERT_FALSE(late.empty());
  for (std::int32_t g : late) EXPECT_EQ(g, late.front());
  EXPECT_NEAR(run.final_position_tick[1], late.front(), 1.0);
}

TEST(ExecStream, ASecondSignalStopsThePenLiftAndHoldsAgain) {
  const robot::RobotDescription robot = sample_robot();
  const formats::Program program = sample_program(robot);
  std::atomic<bool> stop{false};
  std::atomic<bool> abort_lift{false};
  ExecuteOptions options;
  options.stop_requested = &stop;
  options.abort_lift = &abort_lift;
  const SimRun run = run_on_sim(robot, program, servos_at(robot, program.body.samples.front()), options,
                                [&](PtySimulator&) {
                                  std::this_thread::sleep_for(std::chrono::milliseconds(500));
                                  stop = true;  // d1 is then below 10 mm: the lift takes well over 100 ms
                                  std::this_thread::sleep_for(std::chrono::milliseconds(100));
                                  abort_lift = true;
                                });
  EXPECT_EQ(exit_code(run.outcome), kExitInterrupted);
  EXPECT_NE(run.outcome.reason.find("; pen lift stopped: stopped by signal at lift step "), std::string::npos)
      << run.outcome.reason;
  EXPECT_NE(run.outcome.reason.find("; held again"), std::string::npos) << run.outcome.reason;
  expect_safe_writes(robot, run.log);
}

// A fraction so small that the approach would take days is refused by pre-flight before it is
// planned (it used to be sampled until memory ran out), with nothing written to a servo.
TEST(ExecStream, AnApproachTooSlowIsRefusedBeforeItIsPlanned) {
  const robot::RobotDescription robot = sample_robot();
  const formats::Program program = sample_program(robot);
  ExecuteOptions options;
  options.approach_fraction = 1e-6;
  std::vector<SimServoSpec> servos = servos_at(robot, program.body.samples.front());
  servos[0].initial_position_tick += 2000;  // d1 away from the first sample: a real approach
  const SimRun run = run_on_sim(robot, program, servos, options);
  EXPECT_EQ(exit_code(run.outcome), kExitPreflight) << run.outcome.reason;
  EXPECT_NE(run.outcome.reason.find("raise --approach-fraction"), std::string::npos) << run.outcome.reason;
  EXPECT_TRUE(goals_written(run.log).empty());
}

// At the slowest --approach-fraction the pen lift after a signal would crawl for many seconds;
// it takes at most kMaxLiftS (the lift rows of the log count its periods).
TEST(ExecStream, ThePenLiftAfterASignalIsBoundedInTime) {
  const robot::RobotDescription robot = sample_robot();
  const formats::Program program = sample_program(robot);
  std::atomic<bool> stop{false};
  ExecuteOptions options;
  options.stop_requested = &stop;
  options.approach_fraction = kMinApproachFraction;
  options.log_path = temp("lift.csv");
  const SimRun run = run_on_sim(robot, program, servos_at(robot, program.body.samples.front()), options,
                                [&](PtySimulator&) {
                                  std::this_thread::sleep_for(std::chrono::milliseconds(500));
                                  stop = true;  // d1 is then below 10 mm: a lift at 1 % takes over 5 s
                                });
  ASSERT_EQ(exit_code(run.outcome), kExitInterrupted) << run.outcome.reason;
  EXPECT_NE(run.outcome.reason.find("; pen lifted to d1 = 10.00 mm"), std::string::npos) << run.outcome.reason;
  const std::string log = slurp(options.log_path);
  std::size_t lift_rows = 0;
  for (std::size_t at = log.find("\nlift,"); at != std::string::npos; at = log.find("\nlift,", at + 1)) ++lift_rows;
  EXPECT_GT(lift_rows, 0u);
  EXPECT_LE(static_cast<double>(lift_rows) * program.body.period_s, kMaxLiftS + 3 * program.body.period_s);
}

// An interrupted run's log holds only the cycles whose goals went out: every program row's goals
// are the program's (scara-verify and the report match them), and there is one row per sample sent.
TEST(ExecStream, AnInterruptedRunLogsOnlyWhatWasSent) {
  const robot::RobotDescription robot = sample_robot();
  const formats::Program program = sample_program(robot);
  std::atomic<bool> stop{false};
  ExecuteOptions options;
  options.stop_requested = &stop;
  options.log_path = temp("interrupted.csv");
  const SimRun run = run_on_sim(robot, program, servos_at(robot, program.body.samples.front()), options,
                                [&](PtySimulator&) {
                                  std::this_thread::sleep_for(std::chrono::milliseconds(500));
                                  stop = true;
                                });
  ASSERT_EQ(exit_code(run.outcome), kExitInterrupted) << run.outcome.reason;
  // Each program row holds its own sample's goals; the samples streamed are the rows' samples (a
  // sample sent again after a wait repeats its row).
  const std::optional<std::size_t> last = samples_in_order(program, read_log(options.log_path));
  ASSERT_TRUE(last);
  EXPECT_EQ(*last + 1, run.outcome.samples_streamed);
}

}  // namespace
}  // namespace scara::executor
