// Cost of the kinematics the planner calls per path point: FK, IK, reach margin, ticks.
//   build/tests/robot/kinematics_bench
#include <benchmark/benchmark.h>

#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

#include "robot/description_yaml.hpp"
#include "robot/kinematics.hpp"
#include "robot/servo_conversion.hpp"

namespace {

using namespace scara::robot;

const RobotDescription& robot() {
  static const RobotDescription r = [] {
    auto loaded = load_robot_description(std::string(SCARA_SAMPLES_DIR) + "/robot/scara.yaml");
    if (!loaded) throw std::runtime_error(loaded.error().describe());
    return *loaded;
  }();
  return r;
}

std::vector<ToolPose> reachable_poses(std::size_t n) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<ToolPose> poses;
  while (poses.size() < n) {
    const JointVector q{15 + 15 * u(rng), 2.5 * u(rng), 0.05 + 2.5 * std::abs(u(rng)), 2.5 * u(rng)};
    poses.push_back(forward_kinematics(robot().links, q));
  }
  return poses;
}

void BM_ForwardKinematics(benchmark::State& state) {
  const JointVector q{10, 0.3, 1.1, -0.4};
  for (auto _ : state) benchmark::DoNotOptimize(forward_kinematics(robot().links, q));
}
BENCHMARK(BM_ForwardKinematics);

void BM_InverseKinematicsWithLimits(benchmark::State& state) {
  const std::vector<ToolPose> poses = reachable_poses(1024);
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(inverse_kinematics(robot(), poses[i++ & 1023], Elbow::positive));
}
BENCHMARK(BM_InverseKinematicsWithLimits);

void BM_ReachMargin(benchmark::State& state) {
  const std::vector<ToolPose> poses = reachable_poses(1024);
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(reach_margin(robot(), poses[i++ & 1023], Elbow::positive));
}
BENCHMARK(BM_ReachMargin);

void BM_JointToTick(benchmark::State& state) {
  double v = 0.1;
  for (auto _ : state) {
    benchmark::DoNotOptimize(joint_to_tick(robot().joints[3], v));
    v += 1e-6;
  }
}
BENCHMARK(BM_JointToTick);

}  // namespace

BENCHMARK_MAIN();
