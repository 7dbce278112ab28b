// Planning time against the number of outline points (Google Benchmark).
//   planning_bench --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>

#include "compiler/planning/plan.hpp"
#include "planning_test_robot.hpp"

namespace {

using namespace scara;

// A wavy closed outline of n points, 25 mm mean radius, in the reference workspace.
std::vector<geometry::ShapeMm> wavy(int n) {
  geometry::ShapeMm s;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * std::numbers::pi * i / n;
    const double r = 25 + 3 * std::sin(7 * a);
    s.outer.points.push_back({110 + r * std::cos(a), 140 + r * std::sin(a)});
  }
  return {s};
}

void BM_PlanProgram(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const auto shapes = wavy(n);
  compiler::PlanOptions o;
  o.phi_mode = state.range(1) ? compiler::PhiMode::automatic : compiler::PhiMode::constant;
  o.phi_rad = 0.5;
  for (auto _ : state) {
    auto r = compiler::plan_program(compiler::testing::reference_robot(), shapes, o);
    if (!r) state.SkipWithError(r.error().describe().c_str());
    benchmark::DoNotOptimize(r);
  }
  state.counters["points"] = n;
  // Shown as a time: CPU time per iteration per 1000 outline points.
  state.counters["per_1000_points"] =
      benchmark::Counter(n / 1000.0, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_PlanProgram)->ArgsProduct({{250, 1000, 4000}, {0, 1}})->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
