// Streaming benchmark: a long program at a fixed period against the simulator on a pty,
// through execute_program with its CSV log. Prints the period median, lateness percentiles,
// bus bytes per cycle against the baud rate's budget, the age of each joint's freshest measured
// position, the streaming thread's CPU time and heap allocations per cycle, and the round trip of each transaction
// type against its wire time.
//   exec_bench [--duration S] [--period-ms MS] [--realtime-priority P] [--failed-reads N] [--robot R.yaml]
// A pty's bytes are moved by a kernel worker at normal priority: on a loaded machine it can
// stall for tens of ms, which the default 3 failed reads take for a silent servo.
#include <time.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cstdlib>
#include <new>
#include <chrono>
#include <functional>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "exec_fixture.hpp"
#include "executor/dynamixel/bus.hpp"
#include "executor/dynamixel/control_table.hpp"
#include "executor/run/preflight.hpp"
#include "executor/run/run_log.hpp"

using namespace scara;
using namespace scara::executor;

namespace {

// Heap allocations made by the thread that runs the program (counted while t_count_allocations).
std::atomic<std::size_t> g_allocations{0};
thread_local bool t_count_allocations = false;

}  // namespace

void* operator new(std::size_t size) {
  if (t_count_allocations) g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace {

// CPU time this thread has used, in seconds.
double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

struct RoundTrip {
  std::string name;
  double median_us = 0, p99_us = 0, wire_us = 0;
  int return_delay_us = 0;
};

// Times each transaction type of a cycle on the simulated bus (the servos' 500 us return delay).
std::vector<RoundTrip> time_transactions(SerialPort& port, const robot::RobotDescription& robot) {
  constexpr int kRuns = 300;
  constexpr int kReturnDelayUs = 500;
  const robot::Protocol protocol = robot.bus.protocol;
  Bus bus(port, ReplyTiming{robot.bus.baud_rate, kReturnDelayUs, 20000}, protocol);
  const MotionRegisters& regs = motion_registers(protocol);
  const auto id = static_cast<std::uint8_t>(robot.joints[1].servo.id);
  std::array<std::uint8_t, robot::kJointCount> ids{};
  for (std::size_t k = 0; k < robot::kJointCount; ++k) ids[k] = static_cast<std::uint8_t>(robot.joints[k].servo.id);
  const bool v2 = protocol == robot::Protocol::v2;
  const std::size_t ping_bytes = v2 ? protocol2::kInstructionOverhead + protocol2::kStatusOverhead + 3 : 2 * (kPacketOverhead + 1);
  const std::size_t read_bytes = v2 ? protocol2::kInstructionOverhead + 4 + protocol2::kStatusOverhead + regs.position_bytes
                                    : kPacketOverhead + 3 + kPacketOverhead + 1 + regs.position_bytes;
  struct Kind {
    std::string name;
    std::function<bool()> run;
    std::size_t bytes;
    int replies;
  };
  std::vector<Kind> kinds{
      {"PING", [&] { return bool(bus.ping(id)); }, ping_bytes, 1},
      {"READ present position", [&] { return bool(bus.read(id, regs.present_position, regs.position_bytes)); }, read_bytes, 1}};
  if (v2)
    kinds.push_back({"SYNC_READ present position x4",
                     [&] {
                       const auto r = bus.sync_read(regs.present_position, regs.position_bytes, ids);
                       return std::all_of(r.begin(), r.end(), [](const auto& x) { return x.has_value(); });
                     },
                     cycle_read_bytes(protocol), static_cast<int>(robot::kJointCount)});
  std::vector<RoundTrip> out;
  for (const Kind& k : kinds) {
    std::vector<double> us;
    for (int i = 0; i < kRuns; ++i) {
      const auto start = std::chrono::steady_clock::now();
      if (!k.run()) continue;
      us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count());
    }
    if (us.empty()) continue;
    std::sort(us.begin(), us.end());
    out.push_back({k.name, us[us.size() / 2], us[us.size() * 99 / 100], wire_time_us(k.bytes, robot.bus.baud_rate),
                   k.replies * kReturnDelayUs});
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  double duration_s = 60;
  double period_ms = 10;
  int priority = 50;
  int failed_reads = 3;
  std::string robot_path = testing::kArmV1.path;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    if (key == "--duration") duration_s = std::atof(argv[i + 1]);
    else if (key == "--period-ms") period_ms = std::atof(argv[i + 1]);
    else if (key == "--realtime-priority") priority = std::atoi(argv[i + 1]);
    else if (key == "--failed-reads") failed_reads = std::max(1, std::atoi(argv[i + 1]));
    else if (key == "--robot") robot_path = argv[i + 1];
    else {
      std::fprintf(stderr, "usage: exec_bench [--duration S] [--period-ms MS] [--realtime-priority P] [--failed-reads N] [--robot R.yaml]\n");
      return 2;
    }
  }
  const robot::RobotDescription robot = testing::sample_robot(robot_path.c_str());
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
  const double cpu_before_s = thread_cpu_s();
  t_count_allocations = true;
  const ExecuteOutcome outcome = execute_program(*port, robot, program, options);
  t_count_allocations = false;
  const double run_cpu_s = thread_cpu_s() - cpu_before_s;
  const std::vector<RoundTrip> trips = exit_code(outcome) == 0 ? time_transactions(*port, robot) : std::vector<RoundTrip>{};
  (*sim)->stop();
  if (exit_code(outcome) != 0) {
    std::fprintf(stderr, "run stopped (%d): %s\n", exit_code(outcome), outcome.reason.c_str());
    return 1;
  }
  if (!outcome.note.empty()) std::printf("note: %s\n", outcome.note.c_str());

  std::ifstream csv(options.log_path);
  std::string line;
  std::getline(csv, line);
  std::vector<double> wake_s, lateness_us, bytes;
  // Per joint: cycles since its position was last measured, sampled every cycle.
  std::array<std::size_t, robot::kJointCount> since{};
  std::array<std::size_t, robot::kJointCount> worst_age{};
  std::array<double, robot::kJointCount> age_sum{};
  std::size_t rows = 0;
  std::size_t all_rows = 0;  // every cycle of the run: approach and program
  while (std::getline(csv, line)) {
    ++all_rows;
    if (line.rfind("program,", 0) != 0) continue;
    std::vector<std::string> f;
    std::stringstream in(line);
    for (std::string cell; std::getline(in, cell, ',');) f.push_back(cell);
    for (std::size_t k = 0; k < robot::kJointCount; ++k) {
      since[k] = f[8 + k].empty() ? since[k] + 1 : 0;
      worst_age[k] = std::max(worst_age[k], since[k]);
      age_sum[k] += static_cast<double>(since[k]);
    }
    ++rows;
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
  // Pre-flight, torque and the CSV rows are in it too: an upper bound on the loop's own cost.
  std::printf("CPU time of the streaming thread per cycle %.1f us (%.3f s over %zu cycles, pre-flight and log included)\n",
              run_cpu_s * 1e6 / static_cast<double>(all_rows), run_cpu_s, all_rows);
  std::printf("heap allocations of the streaming thread per cycle %.1f (%zu, pre-flight and log included)\n",
              static_cast<double>(g_allocations.load()) / static_cast<double>(all_rows), g_allocations.load());
  std::printf("bus bytes per cycle mean %.1f, max %.0f; budget at %d bps: %.0f bytes per period (%.1f %% used)\n",
              mean_bytes, max_bytes, robot.bus.baud_rate, budget_bytes, 100.0 * mean_bytes / budget_bytes);
  // A position read in this cycle is as old as the time from the cycle's start to its reply;
  // one read k cycles ago is k periods older.
  std::printf("freshest measured position, age in periods at the end of each cycle (mean / max):");
  for (std::size_t k = 0; k < robot::kJointCount; ++k)
    std::printf(" %s %.2f / %zu", std::string(robot::kJointNames[k]).c_str(), age_sum[k] / static_cast<double>(rows), worst_age[k]);
  std::printf("\n");
  for (const RoundTrip& t : trips)
    std::printf("round trip %-28s median %7.0f us, p99 %7.0f us; wire %5.0f us + return delays %4d us\n", t.name.c_str(),
                t.median_us, t.p99_us, t.wire_us, t.return_delay_us);
  std::printf("%s", outcome.summary.c_str());
  return 0;
}
