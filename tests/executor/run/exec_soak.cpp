// Soak bench: fault-free runs of the sample program against the simulator on a pty at the CLI's
// default timeouts (3 failed reads, 3000 us turnaround, 250 ms stall limit), with a CPU hog
// beside them (busy threads at normal priority, one per core by default). Every stop is a
// spurious one. Prints runs, stops and their reasons, the stalls ridden through and the worst
// lateness.
//   exec_soak [--runs N] [--hog-threads N] [--sim-priority P] [--arm protocol1|protocol2]
// --arm protocol2 runs the X-series arm (samples/robot/scara-x.yaml) on Protocol 2.0.
// --sim-priority 0 runs the simulator at normal priority, like a separate scara-sim process:
// its replies then come late more often, which is what the late-reply rules are for.
#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "exec_fixture.hpp"

using namespace scara;
using namespace scara::executor;

int main(int argc, char** argv) {
  int runs = 200;
  int hog_threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  int sim_priority = 51;
  testing::Arm arm = testing::kArmV1;
  for (int i = 1; i < argc; i += 2) {
    const std::string key = argv[i];
    const std::string value = i + 1 < argc ? argv[i + 1] : "";
    if (key == "--runs" && !value.empty()) runs = std::max(1, std::atoi(value.c_str()));
    else if (key == "--hog-threads" && !value.empty()) hog_threads = std::max(0, std::atoi(value.c_str()));
    else if (key == "--sim-priority" && !value.empty()) sim_priority = std::max(0, std::atoi(value.c_str()));
    else if (key == "--arm" && (value == testing::kArmV1.name || value == testing::kArmV2.name))
      arm = value == testing::kArmV1.name ? testing::kArmV1 : testing::kArmV2;
    else
      return std::fprintf(stderr,
                          "usage: exec_soak [--runs N] [--hog-threads N] [--sim-priority P] [--arm protocol1|protocol2]\n"),
             2;
  }
  std::atomic<bool> done{false};
  std::vector<std::thread> hogs;
  for (int t = 0; t < hog_threads; ++t)
    hogs.emplace_back([&done] {
      volatile std::uint64_t x = 0;
      while (!done.load(std::memory_order_relaxed)) x = x + 1;
    });

  const robot::RobotDescription robot = testing::sample_robot(arm.path);
  const formats::Program program = testing::sample_program(robot);
  ExecuteOptions options;  // the CLI's defaults
  options.realtime_priority = 50;
  std::map<std::string, int> stops;
  StallStats stalls;
  std::size_t runs_with_stalls = 0;
  double worst_lateness_us = 0;
  double streamed_s = 0;
  for (int r = 0; r < runs; ++r) {
    const testing::SimRun run = testing::run_on_sim(robot, program, testing::servos_at(robot, program.body.samples.front()),
                                                    options, [](PtySimulator&) {}, /*test_allowances=*/false, sim_priority);
    if (exit_code(run.outcome) != 0) ++stops["exit " + std::to_string(exit_code(run.outcome)) + ": " + run.outcome.reason];
    stalls.add(run.outcome.stalls);
    runs_with_stalls += run.outcome.stalls.host_stalls + run.outcome.stalls.bus_silences > 0;
    worst_lateness_us = std::max(worst_lateness_us, run.outcome.max_lateness_us);
    streamed_s += static_cast<double>(run.outcome.samples_streamed) * program.body.period_s;
  }
  done = true;
  for (std::thread& t : hogs) t.join();

  int stop_count = 0;
  for (const auto& [reason, n] : stops) stop_count += n;
  std::printf("arm %s: runs %d of %.2f s (%.1f s streamed), %d hog threads, simulator priority %d\n", arm.name, runs,
              static_cast<double>(program.body.samples.size()) * program.body.period_s, streamed_s, hog_threads,
              sim_priority);
  std::printf("spurious stops %d\n", stop_count);
  for (const auto& [reason, n] : stops) std::printf("  %d x %s\n", n, reason.c_str());
  std::printf("runs with a stall %zu; host stalls %zu (longest %.1f ms); bus silences %zu (longest %.1f ms)\n",
              runs_with_stalls, stalls.host_stalls, stalls.longest_host_stall_s * 1e3, stalls.bus_silences,
              stalls.longest_bus_silence_s * 1e3);
  std::printf("worst lateness of a program cycle %.0f us\n", worst_lateness_us);
  return stop_count == 0 ? 0 : 1;
}
