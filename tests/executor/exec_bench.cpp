// Streaming benchmark: a long program at a fixed period against the simulator on a pty,
// through execute_program with its CSV log. Prints the period median, lateness percentiles
// and bus bytes per cycle against the baud rate's budget.
//   exec_bench [--duration S] [--period-ms MS] [--realtime-priority P] [--failed-reads N]
// A pty's bytes are moved by a kernel worker at normal priority: on a loaded machine it can
// stall for tens of ms, which the default 3 failed reads take for a silent servo.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "exec_fixture.hpp"
#include "executor/run_log.hpp"

using namespace scara;
using namespace scara::executor;

int main(int argc, char** argv) {
  double duration_s = 60;
  double period_ms = 10;
  int priority = 50;
  int failed_reads = 3;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    if (key == "--duration") duration_s = std::atof(argv[i + 1]);
    else if (key == "--period-ms") period_ms = std::atof(argv[i + 1]);
    else if (key == "--realtime-priority") priority = std::atoi(argv[i + 1]);
    else if (key == "--failed-reads") failed_reads = std::max(1, std::atoi(argv[i + 1]));
    else {
      std::fprintf(stderr, "usage: exec_bench [--duration S] [--period-ms MS] [--realtime-priority P] [--failed-reads N]\n");
      return 2;
    }
  }
  const robot::RobotDescription robot = testing::sample_robot();
  const double period_s = period_ms * 1e-3;
  const robot::JointVector a{10.0, 20 * testing::kDeg, 30 * testing::kDeg, -10 * testing::kDeg};
  const robot::JointVector b{9.0, 45 * testing::kDeg, 55 * testing::kDeg, -35 * testing::kDeg};
  formats::Program program;
  program.header.robot_name = robot.name;
  program.header.robot_fingerprint = robot.fingerprint;
  program.body.period_s = period_s;
  bool forward = true;
  while (static_cast<double>(program.body.samples.size()) * period_s < duration_s) {
    for (robot::ProgramSample s : plan_joint_move(robot, forward ? a : b, forward ? b : a, 0.9, period_s)) {
      s.t_s = static_cast<double>(program.body.samples.size()) * period_s;
      program.body.samples.push_back(s);
    }
    forward = !forward;
  }
  program.body.segments.push_back({robot::SegmentKind::travel, -1, 0, program.body.samples.size()});

  PtySimOptions sim_options;
  sim_options.baud_rate = robot.bus.baud_rate;
  sim_options.realtime_priority = priority > 0 ? priority + 1 : 0;
  auto sim = PtySimulator::start(testing::servos_at(robot, program.body.samples.front()), sim_options);
  if (!sim) return std::fprintf(stderr, "%s\n", sim.error().c_str()), 1;
  auto port = SerialPort::open((*sim)->device_path(), robot.bus.baud_rate);
  if (!port) return std::fprintf(stderr, "%s\n", port.error().describe().c_str()), 1;
  ExecuteOptions options;
  options.log_path = "exec_bench.csv";
  options.realtime_priority = priority;
  options.silent_reads_limit = failed_reads;
  options.corrupt_reads_limit = failed_reads;
  const ExecuteOutcome outcome = execute_program(*port, robot, program, options);
  (*sim)->stop();
  if (outcome.exit_code != 0) {
    std::fprintf(stderr, "run stopped (%d): %s\n", outcome.exit_code, outcome.reason.c_str());
    return 1;
  }
  if (!outcome.note.empty()) std::printf("note: %s\n", outcome.note.c_str());

  std::ifstream csv(options.log_path);
  std::string line;
  std::getline(csv, line);
  std::vector<double> wake_s, lateness_us, bytes;
  while (std::getline(csv, line)) {
    if (line.rfind("program,", 0) != 0) continue;
    std::vector<std::string> f;
    std::stringstream in(line);
    for (std::string cell; std::getline(in, cell, ',');) f.push_back(cell);
    const double t = std::atof(f[2].c_str());
    const double late = std::atof(f[3].c_str());
    wake_s.push_back(t + late * 1e-6);
    lateness_us.push_back(late);
    bytes.push_back(std::atof(f.back().c_str()));
  }
  std::vector<double> periods_ms;
  for (std::size_t i = 1; i < wake_s.size(); ++i) periods_ms.push_back((wake_s[i] - wake_s[i - 1]) * 1e3);
  std::sort(periods_ms.begin(), periods_ms.end());
  const double median_ms = periods_ms[periods_ms.size() / 2];
  const LatenessStats late = lateness_stats(lateness_us);
  double mean_bytes = 0;
  for (double b : bytes) mean_bytes += b;
  mean_bytes /= static_cast<double>(bytes.size());
  const double max_bytes = *std::max_element(bytes.begin(), bytes.end());
  const double budget_bytes = robot.bus.baud_rate / 10.0 * period_s;
  std::printf("cycles %zu at %.1f ms (%.1f s), baud %d, SCHED_FIFO %s, return delay 500 us\n", wake_s.size(), period_ms,
              static_cast<double>(wake_s.size()) * period_s, robot.bus.baud_rate, outcome.note.empty() && priority > 0 ? "on" : "off");
  std::printf("period median %.4f ms (%+.3f %% of the period)\n", median_ms, 100.0 * (median_ms - period_ms) / period_ms);
  std::printf("lateness p50 %.0f us, p99 %.0f us, max %.0f us\n", late.p50_us, late.p99_us, late.max_us);
  std::printf("bus bytes per cycle mean %.1f, max %.0f; budget at %d bps: %.0f bytes per period (%.1f %% used)\n",
              mean_bytes, max_bytes, robot.bus.baud_rate, budget_bytes, 100.0 * mean_bytes / budget_bytes);
  std::printf("%s", outcome.summary.c_str());
  return 0;
}
