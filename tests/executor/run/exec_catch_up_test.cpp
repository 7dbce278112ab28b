// Goals that reach the servos late must not leave a servo behind. The simulator's backlog fault
// holds the host's writes (and reads) in the pty for 80 ms and then delivers them at once, as a
// stalled USB stack does; the run is at full speed, where a servo behind can never close the
// gap at the planned speed. The streamer holds the timeline while no servo answers (catch_up.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "base/exit_codes.hpp"
#include "exec_fixture.hpp"
#include "exec_process.hpp"
#include "executor/dynamixel/control_table.hpp"
#include "executor/run/catch_up.hpp"
#include "robot/servo_conversion.hpp"

namespace scara::executor {
namespace {

using namespace testing;

// A long move at the joints' full velocity limits: theta2 and theta3 over 120 degrees.
formats::Program full_speed_program(const robot::RobotDescription& robot) {
  formats::Program p = sample_program(robot, 1.0);
  const robot::JointVector a{10.0, -60 * kDeg, -60 * kDeg, 0}, b{10.0, 60 * kDeg, 60 * kDeg, 0};
  p.body.samples.clear();
  for (robot::ProgramSample s : plan_joint_move(robot, a, b, 1.0, p.body.period_s)) {
    s.t_s = static_cast<double>(p.body.samples.size()) * p.body.period_s;
    p.body.samples.push_back(s);
  }
  p.body.segments = {{robot::SegmentKind::travel, -1, 0, p.body.samples.size()}};
  return p;
}

struct LogRow {
  std::string phase;
  std::array<std::string, robot::kJointCount> goal, present;
  double following_error = 0;
};

std::vector<LogRow> read_log(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // header
  std::vector<LogRow> rows;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) f.push_back(cell);
    if (line.ends_with(',')) f.emplace_back();
    LogRow r;
    r.phase = f.at(0);
    for (std::size_t k = 0; k < robot::kJointCount; ++k) {
      r.goal[k] = f.at(4 + k);
      r.present[k] = f.at(8 + k);
    }
    r.following_error = f.at(12).empty() ? 0 : std::stod(f.at(12));
    rows.push_back(r);
  }
  return rows;
}

class CatchUpOnArm : public ::testing::TestWithParam<Arm> {};

// The largest theta3 following error from row `from` on, rad: its present position against the
// goal of the cycle before, as the streamer measures it (the log's own column is the first servo read's).
double worst_theta3_error(const robot::JointDescription& theta3, const std::vector<LogRow>& rows, std::size_t from) {
  double worst = 0;
  for (std::size_t n = std::max<std::size_t>(from, 1); n < rows.size(); ++n)
    if (rows[n].phase == "program" && rows[n - 1].phase == "program" && !rows[n].present[2].empty())
      worst = std::max(worst, std::abs(robot::tick_to_joint(theta3, std::stoi(rows[n].present[2])) -
                                       robot::tick_to_joint(theta3, std::stoi(rows[n - 1].goal[2]))));
  return worst;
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
  ASSERT_GE(start, 1u);
  const double step_rad = std::abs(robot::tick_to_joint(theta3, std::stoi(rows[start].goal[2])) -
                                   robot::tick_to_joint(theta3, std::stoi(rows[start - 1].goal[2])));
  EXPECT_GT(step_rad / program.body.period_s, 0.5 * theta3.limits.velocity) << "the backlog came while theta3 was slow";

  // After the silence theta3 is never over half its limit (the summary's flag). Without the hold
  // it came out 80 ms of full-speed motion behind, over its limit: the run stopped (exit 14).
  // What stays: a servo restarted from rest trails by about a period more than before while it
  // cruises at the planned speed (catch_up.hpp), which the bound below covers.
  const double worst = worst_theta3_error(theta3, rows, start), settled = worst_theta3_error(theta3, rows, best_end + 10);
  const double period_of_motion = theta3.limits.velocity * program.body.period_s;
  std::printf("[ figures ] %s: silence %zu cycles; theta3 following error after it: max %.3f deg, from 100 ms on %.3f deg; "
              "without the fault %.3f deg (limit %.2f deg, a period at its velocity limit %.3f deg); the run ended %.0f ms "
              "later than planned\n",
              GetParam().name, best_length, worst / kDeg, settled / kDeg, lag / kDeg, theta3.limits.following_error / kDeg,
              period_of_motion / kDeg, run.outcome.stalls.timeline_shift_s * 1e3);
  EXPECT_LT(worst, 0.5 * theta3.limits.following_error);
  EXPECT_LE(settled, lag + 2 * period_of_motion);
  if (!HasFailure()) std::remove(log.c_str());
  std::remove(clean_log.c_str());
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

}  // namespace
}  // namespace scara::executor
