// Planning time against the number of outline points, and against the number of rings with
// the ordering on and off (Google Benchmark).
//   planning_bench --benchmark_counters_tabular=true
//   planning_bench --benchmark_filter=BM_PlanRings --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "compiler/planning/plan.hpp"
#include "planning_shapes.hpp"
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

// n squares, one per cell of a square grid over the same 110 x 100 mm of the workspace: more
// rings, smaller and closer (4 seam candidates each; a photo's rings have up to 24).
std::vector<geometry::ShapeMm> ring_grid(int n) {
  const int columns = static_cast<int>(std::ceil(std::sqrt(1.1 * n)));
  const double pitch = 110.0 / columns;
  std::vector<geometry::ShapeMm> shapes;
  for (int k = 0; k < n; ++k)
    shapes.push_back(compiler::testing::square(50 + pitch * (k % columns + 0.5), 80 + pitch * (k / columns + 0.5), 0.5 * pitch));
  return shapes;
}

void BM_PlanRings(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const auto shapes = ring_grid(n);
  compiler::PlanOptions o;
  o.optimize_order = state.range(1) != 0;
  double penup_s = 0;
  for (auto _ : state) {
    auto r = compiler::plan_program(compiler::testing::reference_robot(), shapes, o);
    if (!r) {
      state.SkipWithError(r.error().describe().c_str());
      break;
    }
    penup_s = r->report.penup_time_s;
  }
  state.counters["rings"] = n;
  state.counters["order"] = static_cast<double>(state.range(1));
  state.counters["penup_s"] = penup_s;
}
BENCHMARK(BM_PlanRings)
    ->ArgsProduct({{10, 30, 100, 300, 1000}, {0, 1}})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
