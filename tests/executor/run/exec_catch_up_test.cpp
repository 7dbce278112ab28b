// Goals that reach the servos late must not leave a servo behind, nor may a timeline that waited.
// The simulator's backlog fault holds the host's writes (and reads) in the pty for 80 ms and then
// delivers them at once, as a stalled USB stack does; a SIGSTOP of scara-exec for 80 ms is a
// stalled host. The run is at full speed, where a servo behind can never close the gap at the
// planned speed: the streamer holds the timeline while no servo answers or one is far behind,
// then resumes slower than planned (catch_up.hpp), and every revolute joint is back under a
// tenth of its following-error limit within kBackWithinS (100 ms) of the wait.
#include <gtest/gtest.h>

#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "base/exit_codes.hpp"
#include "exec_checks.hpp"
#include "exec_fixture.hpp"
#include "exec_process.hpp"
#include "run_log_rows.hpp"
#include "executor/dynamixel/control_table.hpp"
#include "executor/run/catch_up.hpp"
#include "formats/jprog.hpp"
#include "robot/servo_conversion.hpp"

namespace scara::executor {
namespace {

using namespace testing;

// After a wait, every revolute joint is back under this share of its following-error limit ...
constexpr double kBackShare = 0.1;
// ... within this time of the first cycle after it (half the resume ramp: the rest of the ramp
// is margin for this shared test machine).
constexpr double kBackWithinS = 0.1;

// A long move at the joints' full velocity limits: theta2 and theta3 over 120 degrees, theta4
// over 40 at a third of their pace (on the Protocol 1.0 arm an AX-12A, 0.29 deg a tick: a tenth
// of its limit is 1.7 ticks, and at full pace its goals' tick rounding alone lags it by 2).
formats::Program full_speed_program(const robot::RobotDescription& robot) {
  formats::Program p = sample_program(robot, 1.0);
  const robot::JointVector a{10.0, -60 * kDeg, -60 * kDeg, -20 * kDeg}, b{10.0, 60 * kDeg, 60 * kDeg, 20 * kDeg};
  p.body.samples.clear();
  for (robot::ProgramSample s : plan_joint_move(robot, a, b, 1.0, p.body.period_s)) {
    s.t_s = static_cast<double>(p.body.samples.size()) * p.body.period_s;
    p.body.samples.push_back(s);
  }
  p.body.segments = {{robot::SegmentKind::travel, -1, 0, p.body.samples.size()}};
  return p;
}

class CatchUpOnArm : public ::testing::TestWithParam<Arm> {};

// Joint k's following error in row n, rad: its present position against the goal of the cycle
// before, as the streamer measures it; none when k was not read (Protocol 1.0 reads one servo a cycle).
std::optional<double> joint_error(const robot::JointDescription& joint, const std::vector<LogRow>& rows, std::size_t n,
                                  std::size_t k) {
  if (n == 0 || rows[n].phase != "program" || rows[n - 1].phase != "program" || rows[n].present[k].empty()) return std::nullopt;
  return std::abs(robot::tick_to_joint(joint, std::stoi(rows[n].present[k])) - robot::tick_to_joint(joint, std::stoi(rows[n - 1].goal[k])));
}

// The largest theta3 following error from row `from` on, rad.
double worst_theta3_error(const robot::JointDescription& theta3, const std::vector<LogRow>& rows, std::size_t from) {
  double worst = 0;
  for (std::size_t n = from; n < rows.size(); ++n)
    if (const auto e = joint_error(theta3, rows, n, 2)) worst = std::max(worst, *e);
  return worst;
}

// Whether the timeline waited at row n: the cycle woke over a period late (the host stalled) or
// no servo answered in it. A loaded machine adds such waits of its own after the one a test makes.
bool waited_at(const LogRow& row, double period_s) {
  const bool read = std::any_of(row.present.begin(), row.present.end(), [](const std::string& s) { return !s.empty(); });
  return row.phase == "program" && (row.lateness_us > period_s * 1e6 || !read);
}

// How the revolute joints came back after the wait that ended at row `from`, and after every
// wait the machine added later.
struct Recovery {
  std::array<double, robot::kJointCount> worst_rad{};  //!< max following error from `from` on
  //! The longest time from a wait (the one at `from` or a later one) to the first cycle after the
  //! last read over kBackShare that followed it, s.
  double back_s = 0;
  std::size_t later_waits = 0;       //!< cycles after `from` in which the timeline waited again
  //! Revolute joints' reads after the wait at `from` was recovered from: after the last read over
  //! kBackShare before the machine's next wait (a later wait's own recovery is back_s's to bound).
  std::size_t reads_after_back = 0;
};

Recovery recovery(const robot::RobotDescription& robot, const std::vector<LogRow>& rows, std::size_t from, double period_s) {
  Recovery r;
  std::size_t last_wait = from, last_over = from;
  bool over = false;
  for (std::size_t n = from; n < rows.size(); ++n) {
    if (n > from && waited_at(rows[n], period_s)) last_wait = n, ++r.later_waits;
    for (std::size_t k = 1; k < robot::kJointCount; ++k)
      if (const auto e = joint_error(robot.joints[k], rows, n, k)) {
        r.worst_rad[k] = std::max(r.worst_rad[k], *e);
        if (*e < kBackShare * robot.joints[k].limits.following_error) continue;
        if (last_wait == from) last_over = n, over = true;
        r.back_s = std::max(r.back_s, static_cast<double>(n + 1 - last_wait) * period_s);
      }
  }
  for (std::size_t n = over ? last_over + 1 : from; n < rows.size(); ++n)
    for (std::size_t k = 1; k < robot::kJointCount; ++k) r.reads_after_back += joint_error(robot.joints[k], rows, n, k).has_value();
  return r;
}

// The premise: the program moves theta3 at over half its velocity limit into row n's sample (the
// plan's, not the rows': the row before may be a sample sent again).
void expect_theta3_fast_at(const robot::RobotDescription& robot, const formats::Program& program, const std::vector<LogRow>& rows,
                           std::size_t n) {
  ASSERT_GE(rows[n].sample, 1u);
  const robot::JointDescription& theta3 = robot.joints[2];
  const auto& samples = program.body.samples;
  const double step_rad = std::abs(robot::tick_to_joint(theta3, samples[rows[n].sample].goal_tick[2]) -
                                   robot::tick_to_joint(theta3, samples[rows[n].sample - 1].goal_tick[2]));
  EXPECT_GT(step_rad / program.body.period_s, 0.5 * theta3.limits.velocity) << "the wait came while theta3 was slow";
}

// The figures, then the bound: every revolute joint back under kBackShare within kBackWithinS.
void report_and_check(const char* what, const robot::RobotDescription& robot, const Recovery& r, double later_s) {
  std::printf("[ figures ] %s: max following error after it theta2 %.3f, theta3 %.3f, theta4 %.3f deg (limit 5.00 deg); "
              "every revolute joint under %.0f %% of its limit %.0f ms after it (or after any of the %zu later cycles the machine "
              "made wait); the run ended %.0f ms later than planned\n",
              what, r.worst_rad[1] / kDeg, r.worst_rad[2] / kDeg, r.worst_rad[3] / kDeg, kBackShare * 100, r.back_s * 1e3,
              r.later_waits, later_s * 1e3);
  EXPECT_LE(r.back_s, kBackWithinS);
  EXPECT_GE(r.reads_after_back, 30u) << "too few reads after the recovery to show it";
  for (std::size_t k = 1; k < robot::kJointCount; ++k) EXPECT_LT(r.worst_rad[k], robot.joints[k].limits.following_error);
}

SimRun run_logged(const robot::RobotDescription& robot, const formats::Program& program, std::initializer_list<const char*> faults,
                  const std::string& log_path) {
  ExecuteOptions options;
  options.log_path = log_path;
  std::remove(log_path.c_str());
  return run_on_sim(robot, program, with_faults(servos_at(robot, program.body.samples.front()), faults), options);
}

TEST_P(CatchUpOnArm, GoalsHeldBackByTheLinkLeaveNoServoBehind) {
  const robot::RobotDescription robot = sample_robot(GetParam().path);
  const formats::Program program = full_speed_program(robot);
  const robot::JointDescription& theta3 = robot.joints[2];
  // Without a fault: the lag of a servo at full speed, what the run comes back to.
  const std::string clean_log = temp(std::string("catch-up-clean-") + GetParam().name + ".csv");
  const SimRun clean = run_logged(robot, program, {}, clean_log);
  ASSERT_EQ(exit_code(clean.outcome), kExitOk) << clean.outcome.reason;
  const double lag = worst_theta3_error(theta3, read_log(clean_log), 0);

  // 0.6 s into the simulator's clock: pre-flight and the short approach are over, theta3 cruises.
  const std::string log = temp(std::string("catch-up-") + GetParam().name + ".csv");
  const SimRun run = run_logged(robot, program, {"backlog=3:0.6:80"}, log);
  ASSERT_EQ(exit_code(run.outcome), kExitOk) << run.outcome.reason;
  EXPECT_EQ(run.outcome.samples_streamed, program.body.samples.size());
  EXPECT_GE(run.outcome.stalls.bus_silences, 1u) << "the backlog was not seen";
  EXPECT_GE(run.outcome.stalls.timeline_shift_s, 0.05) << "the timeline waited for the held goals";

  const std::vector<LogRow> rows = read_log(log);
  // The silence: the longest run of program cycles in which no servo answered.
  std::size_t best_end = 0, best_length = 0, length = 0;
  for (std::size_t n = 0; n < rows.size(); ++n) {
    const bool read = std::any_of(rows[n].present.begin(), rows[n].present.end(), [](const std::string& s) { return !s.empty(); });
    length = rows[n].phase == "program" && !read ? length + 1 : 0;
    if (length > best_length) best_length = length, best_end = n;
  }
  ASSERT_GE(best_length, 5u) << "no silence of 80 ms in the log";
  // The premise: theta3 was moving at over half its velocity limit when the silence began.
  const std::size_t start = best_end + 1 - best_length;
  expect_theta3_fast_at(robot, program, rows, start);

  // After the silence theta3 is never over half its limit (the summary's flag). Without the hold
  // it came out 80 ms of full-speed motion behind, over its limit: the run stopped (exit 14).
  // From 100 ms on it is within two periods of motion of its lag without the fault (without the
  // slower resume a Protocol 2.0 servo kept trailing by more than a period until the move slowed).
  const double worst = worst_theta3_error(theta3, rows, start), settled = worst_theta3_error(theta3, rows, best_end + 10);
  const double period_of_motion = theta3.limits.velocity * program.body.period_s;
  std::printf("[ figures ] %s: silence %zu cycles; theta3 following error after it: max %.3f deg, from 100 ms on %.3f deg; "
              "without the fault %.3f deg (limit %.2f deg, a period at its velocity limit %.3f deg); the run ended %.0f ms "
              "later than planned\n",
              GetParam().name, best_length, worst / kDeg, settled / kDeg, lag / kDeg, theta3.limits.following_error / kDeg,
              period_of_motion / kDeg, run.outcome.stalls.timeline_shift_s * 1e3);
  EXPECT_LT(worst, 0.5 * theta3.limits.following_error);
  EXPECT_LE(settled, lag + 2 * period_of_motion);
  // The resume: slower than planned after the silence, then every servo back on its goal.
  expect_samples_in_order(program, rows);
  expect_safe_writes(robot, run.log);
  EXPECT_GE(run.outcome.stalls.resume_ramps, 1u);
  EXPECT_NE(run.outcome.summary.find("resumed slower: "), std::string::npos) << run.outcome.summary;
  report_and_check((std::string(GetParam().name) + ", an 80 ms backlog").c_str(), robot,
                   recovery(robot, rows, best_end + 1, program.body.period_s), run.outcome.stalls.timeline_shift_s);
  if (!HasFailure()) std::remove(log.c_str());
  std::remove(clean_log.c_str());
}

// scara-exec's own process stopped for 80 ms (a real host stall) while theta3 cruises, against
// a separate scara-sim: the timeline waits at the last goal, then resumes slower.
TEST_P(CatchUpOnArm, AfterTheExecutorStoppedFor80MsEveryJointIsBackUnderATenthWithin100Ms) {
  const robot::RobotDescription robot = sample_robot(GetParam().path);
  const formats::Program program = full_speed_program(robot);
  const std::string name = std::string("sigstop-") + GetParam().name;
  const std::string jprog = temp(name + ".jprog"), log = temp(name + ".csv");
  {
    auto text = formats::write_jprog(program);
    ASSERT_TRUE(text) << text.error().describe();
    std::ofstream(jprog) << *text;
  }
  std::remove(log.c_str());
  std::vector<std::string> at_start;  // the servos rest at the first sample: the approach is one step
  for (std::size_t k = 0; k < robot::kJointCount; ++k)
    at_start.insert(at_start.end(), {"--fault", "position=" + std::to_string(robot.joints[k].servo.id) + ":" +
                                                    std::to_string(program.body.samples.front().goal_tick[k])});
  const std::string sim_out = temp(name + "-sim.out"), sim_err = temp(name + "-sim.err");
  const auto [sim, device] = start_scara_sim(at_start, sim_out, sim_err, GetParam().path);
  ASSERT_FALSE(device.empty()) << slurp(sim_err);
  const std::string out = temp(name + ".out"), err = temp(name + ".err");
  const pid_t exec = spawn({SCARA_EXEC_PATH, jprog, "--robot", GetParam().path, "--port", device, "--log", log,
                            "--approach-fraction", "1"},
                           out, err);
  ASSERT_GT(exec, 0);
  // 0.5 s into the program (its rows are flushed as they go): theta3 cruises at its limit.
  const auto program_rows = [&] {
    const std::string text = slurp(log);
    std::size_t n = 0;
    for (std::size_t at = text.find("\nprogram,"); at != std::string::npos; at = text.find("\nprogram,", at + 1)) ++n;
    return n;
  };
  for (int waited_ms = 0; program_rows() < 50 && waited_ms < 20000; waited_ms += 2)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  kill(exec, SIGSTOP);
  std::this_thread::sleep_for(std::chrono::milliseconds(80));
  kill(exec, SIGCONT);
  const Result r = wait_for(exec, out, err);
  kill(sim, SIGTERM);
  wait_for(sim, sim_out, sim_err);
  ASSERT_EQ(r.exit_code, kExitOk) << r.err;
  EXPECT_NE(r.out.find("resumed slower: "), std::string::npos) << r.out;

  const std::vector<LogRow> rows = read_log(log);
  expect_samples_in_order(program, rows);
  // The stall: the program cycle that woke latest, at least 60 ms late.
  std::size_t stalled = 0;
  for (std::size_t n = 0; n < rows.size(); ++n)
    if (rows[n].phase == "program" && rows[n].lateness_us > rows[stalled].lateness_us) stalled = n;
  ASSERT_GE(rows[stalled].lateness_us, 60e3) << "the stop was not seen";
  expect_theta3_fast_at(robot, program, rows, stalled);
  const std::string ended = "the run ended ";
  const std::size_t at = r.out.find(ended);
  ASSERT_NE(at, std::string::npos) << r.out;
  report_and_check((std::string(GetParam().name) + ", scara-exec stopped 80 ms").c_str(), robot,
                   recovery(robot, rows, stalled, program.body.period_s), std::stod(r.out.substr(at + ended.size())) / 1e3);
  if (!HasFailure()) std::remove(log.c_str());
  std::remove(jprog.c_str());
}

INSTANTIATE_TEST_SUITE_P(Arms, CatchUpOnArm, ::testing::Values(kArmV1, kArmV2),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(CatchUp, HoldsFromHalfTheLimitAndReleasesUnderAQuarter) {
  const robot::RobotDescription robot = sample_robot();
  CatchUp c(robot);
  const double limit = robot.joints[2].limits.following_error;
  c.on_error(2, 0.45 * limit);
  EXPECT_FALSE(c.holding());
  c.on_error(2, 0.55 * limit);
  EXPECT_TRUE(c.holding());
  EXPECT_TRUE(c.behind(2));
  c.on_error(2, 0.3 * limit);  // closing the gap, not yet back
  EXPECT_TRUE(c.holding());
  c.on_error(1, 0.0);  // another joint on its goal does not release theta3
  EXPECT_TRUE(c.holding());
  c.on_error(2, 0.2 * limit);
  EXPECT_FALSE(c.holding());
}

TEST(CatchUp, TheServoBehindGoesAtItsVelocityLimitTheOthersAsPlanned) {
  const robot::RobotDescription robot = sample_robot();
  CatchUp c(robot);
  c.on_error(2, robot.joints[2].limits.following_error);
  const std::array<std::uint16_t, robot::kJointCount> planned{10, 20, 30, 40};
  const auto speeds = c.speeds(planned);
  EXPECT_EQ(speeds[0], 10);
  EXPECT_EQ(speeds[1], 20);
  EXPECT_EQ(speeds[3], 40);
  const double limit_units = robot::joint_speed_to_moving_speed(robot.joints[2], robot.joints[2].limits.velocity);
  EXPECT_LE(speeds[2], limit_units);
  EXPECT_GT(speeds[2], limit_units - 1);
}

// The pattern a resume ramp sends: true moves on to the next sample, false sends this one again.
std::vector<bool> ramp_pattern(ResumeRamp& ramp, int cycles) {
  std::vector<bool> out;
  for (int n = 0; n < cycles; ++n) out.push_back(ramp.advance());
  return out;
}

TEST(ResumeRamp, OutsideARampEveryCycleMovesOn) {
  ResumeRamp ramp;
  EXPECT_FALSE(ramp.active());
  for (bool next : ramp_pattern(ramp, 50)) EXPECT_TRUE(next);
}

// Rate 1/2 rising to 1: 15 of the ramp's 20 cycles move on (N + sum of N + n, over 2N), the first
// does, none is skipped (one sample a cycle at most), no two repeats in a row (never under half
// the rate), more repeats early than late; then every cycle moves on.
TEST(ResumeRamp, HalfTheRateRisingToAllOfItOverTheRamp) {
  ResumeRamp ramp;
  ramp.start();
  EXPECT_TRUE(ramp.active());
  const std::vector<bool> pattern = ramp_pattern(ramp, kResumeRampPeriods);
  EXPECT_FALSE(ramp.active());
  const long moved_on = std::count(pattern.begin(), pattern.end(), true);
  const int n = kResumeRampPeriods;
  EXPECT_EQ(moved_on, (n + n * n + n * (n - 1) / 2) / (2 * n));
  EXPECT_EQ(moved_on, 15);
  EXPECT_TRUE(pattern.front());
  for (std::size_t c = 1; c < pattern.size(); ++c) EXPECT_TRUE(pattern[c] || pattern[c - 1]) << "two repeats at cycle " << c;
  const auto half = pattern.begin() + n / 2;
  EXPECT_GT(std::count(pattern.begin(), half, false), std::count(half, pattern.end(), false));
  for (bool next : ramp_pattern(ramp, 50)) EXPECT_TRUE(next);
}

// A wait during a ramp starts it again from half the rate; the pattern is the same every time.
TEST(ResumeRamp, AWaitStartsItAgainAndThePatternRepeats) {
  ResumeRamp ramp;
  ramp.start();
  const std::vector<bool> first = ramp_pattern(ramp, kResumeRampPeriods);
  ramp.start();
  ramp_pattern(ramp, 7);
  EXPECT_EQ(ramp.cycles(), 7);
  ramp.start();
  EXPECT_EQ(ramp.cycles(), 0);
  EXPECT_EQ(ramp_pattern(ramp, kResumeRampPeriods), first);
}

}  // namespace
}  // namespace scara::executor
