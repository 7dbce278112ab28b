// The per-cycle CSV, the summary's percentiles and the progress display.
#include "executor/run/run_log.hpp"
#include "base/number_text.hpp"

#include <gtest/gtest.h>

#include <tuple>

#include <cstdio>
#include <string>

#include "exec_fixture.hpp"

namespace scara::executor {
namespace {

std::string read_all(std::FILE* f) {
  std::rewind(f);
  std::string text;
  for (int c; (c = std::fgetc(f)) != EOF;) text.push_back(static_cast<char>(c));
  return text;
}

TEST(RunLog, LatenessPercentilesByNearestRank) {
  std::vector<double> v;
  for (int i = 1; i <= 200; ++i) v.push_back(i);
  const LatenessStats s = lateness_stats(v);
  EXPECT_EQ(s.p50_us, 100);
  EXPECT_EQ(s.p99_us, 198);
  EXPECT_EQ(s.max_us, 200);
  EXPECT_EQ(lateness_stats({}).max_us, 0);
}

TEST(RunLog, WritesOneFlushedRowPerCycleAndSummarisesTheProgramPhase) {
  const robot::RobotDescription robot = testing::sample_robot();
  std::FILE* f = std::tmpfile();
  RunLog log(robot, f, 0.01);
  log.set_phase("approach");
  log.on_cycle({0, 0.0, 50, {0, 2048, 2048, 512}, std::nullopt, 0, 0, 44});
  log.set_phase("program");
  CycleRecord read{7, 0.07, 120, {8192, 2048, 2048, 512}, 1, 2060, 12 / 4096.0 * 2 * 3.14159265358979, 44};
  read.present[1] = read.present_tick;
  read.joint_following_error[1] = read.following_error;
  log.on_cycle(read);
  log.on_cycle({8, 0.08, 15000, {8192, 2048, 2048, 512}, std::nullopt, 0, 0, 28});
  EXPECT_EQ(read_all(f),
            "phase,sample,t_s,lateness_us,goal_d1,goal_theta2,goal_theta3,goal_theta4,present_d1,present_theta2,"
            "present_theta3,present_theta4,following_error,bus_bytes\n"
            "approach,0,0.000,50.0,0,2048,2048,512,,,,,,44\n"
            "program,7,0.070,120.0,8192,2048,2048,512,,2060,,,1.0547,44\n"
            "program,8,0.080,15000.0,8192,2048,2048,512,,,,,,28\n");
  const RunSummary s = log.summary();
  EXPECT_EQ(s.cycles, 2u);
  EXPECT_EQ(s.lateness.max_us, 15000);
  EXPECT_EQ(s.late_cycles, 1u) << "15 ms late at a 10 ms period";
  EXPECT_EQ(s.max_bus_bytes, 44u);
  EXPECT_NEAR(s.max_following_error[1] * 180 / 3.14159265358979, 1.0547, 1e-3);
  // theta2's error moves the tool by the error times the reach from axis 2 (l2 + l3 + l4 at zero).
  EXPECT_NEAR(s.max_following_error_tool_mm[1], s.max_following_error[1] * (130 + 110 + 30), 0.01);
  std::fclose(f);
}

// A following error over half its limit is flagged in the summary with its sample and the pen's
// state; one under half is not.
TEST(RunLog, TheSummaryFlagsAFollowingErrorOverHalfItsLimit) {
  const robot::RobotDescription robot = testing::sample_robot();
  const double limit = robot.joints[2].limits.following_error;
  RunLog log(robot, nullptr, 0.01);
  for (const auto& [sample, error, pen] : {std::tuple{10u, 0.4, true}, std::tuple{11u, 0.6, false}, std::tuple{12u, 0.55, true}}) {
    CycleRecord r{sample, sample * 0.01, 50, {8192, 2048, 2048, 512}, 2, 2048, error * limit, 44};
    r.present[2] = r.present_tick;
    r.joint_following_error[2] = r.following_error;
    r.pen_down = pen;
    log.on_cycle(r);
  }
  const std::string text = format_summary(log.summary());
  EXPECT_NE(text.find("theta3 " + scara::format_fixed(0.6 * limit * 180 / 3.14159265358979, 3) + " deg"), std::string::npos) << text;
  EXPECT_NE(text.find(": OVER HALF its limit " + scara::format_fixed(limit * 180 / 3.14159265358979, 3) +
                      " deg, at sample 11 with the pen up"),
            std::string::npos)
      << text;
  EXPECT_EQ(text.find("OVER HALF"), text.rfind("OVER HALF")) << "one joint flagged, once: " << text;
}

// The stalls' lines: the catch-up holds and the resume ramps each get theirs, only when there were any.
TEST(RunLog, TheStallsSayHowLongTheTimelineWaitedAndResumedSlower) {
  StallStats stalls;
  EXPECT_EQ(format_stalls(stalls), "stalls: none\n");
  stalls.bus_silences = 2;
  stalls.longest_bus_silence_s = 0.0812;
  stalls.timeline_shift_s = 0.13;
  stalls.catch_up_holds = 1;
  stalls.longest_catch_up_s = 0.02;
  stalls.resume_ramps = 3;
  stalls.longest_resume_ramp_s = 0.2;
  stalls.resume_delay_s = 0.12;
  EXPECT_EQ(format_stalls(stalls),
            "stalls ridden through: host 0 (longest 0.0 ms, the run ended 130.0 ms later than planned), bus silent 2 "
            "(longest 81.2 ms)\n"
            "caught up: the timeline waited 1 times for a servo behind its goal (longest 20.0 ms)\n"
            "resumed slower: 3 times after the timeline waited, from half the planned rate up to it (longest ramp "
            "200.0 ms, adding 120.0 ms to the run)\n");
}

TEST(RunLog, ProgressIsABarOnATerminalAndLinesOtherwise) {
  std::FILE* tty = std::tmpfile();
  ProgressDisplay bar(tty, true, 0, 20, 0.01);
  for (std::size_t i = 0; i < 20; ++i) bar.on_cycle({i, 0, 0, {}, std::nullopt, 0, 0, 0});
  bar.finish();
  const std::string b = read_all(tty);
  EXPECT_NE(b.find("\r[##############################] 20/20  0.2 s elapsed, 0.0 s left"), std::string::npos) << b;
  std::FILE* plain = std::tmpfile();
  ProgressDisplay lines(plain, false, 0, 250, 0.01);
  for (std::size_t i = 0; i < 250; ++i) lines.on_cycle({i, 0, 0, {}, std::nullopt, 0, 0, 0});
  EXPECT_EQ(read_all(plain),
            "sample 100/250  1.0 s elapsed, 1.5 s left\nsample 200/250  2.0 s elapsed, 0.5 s left\n"
            "sample 250/250  2.5 s elapsed, 0.0 s left\n");
  std::fclose(tty);
  std::fclose(plain);
}

}  // namespace
}  // namespace scara::executor
