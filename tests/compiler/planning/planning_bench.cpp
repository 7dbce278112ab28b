// Planning time against the number of outline points, and against the number of rings with
// the ordering on and off (Google Benchmark). After BM_PlanRings it prints the growth of the
// planning time with the rings (the exponent k of time ~ rings^k, fitted over 10..1000 rings
// and between neighbouring counts) and the pen-up time per ring count.
//   planning_bench
//   planning_bench --benchmark_filter=BM_PlanRings
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <utility>
#include <vector>

#include "compiler/planning/plan.hpp"
#include "planning_shapes.hpp"
#include "planning_test_robot.hpp"
#include "tests/growth_exponent.hpp"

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

// The console's table (counters as columns, no colour), keeping BM_PlanRings' CPU and pen-up times.
class RingsReporter : public benchmark::ConsoleReporter {
 public:
  RingsReporter() : ConsoleReporter(OO_Tabular) {}
  struct Figures {
    double cpu_ms = 0;
    double penup_s = 0;
  };
  std::map<std::pair<int, int>, Figures> by_rings_and_order;  // (rings, ordering on)

  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& run : runs) {
      if (run.run_name.function_name != "BM_PlanRings" || run.error_occurred || run.run_type != Run::RT_Iteration) continue;
      const int rings = static_cast<int>(run.counters.at("rings").value);
      const int order = static_cast<int>(run.counters.at("order").value);
      by_rings_and_order[{rings, order}] = {run.GetAdjustedCPUTime(), run.counters.at("penup_s").value};
    }
  }
};

void print_growth(const RingsReporter& reporter) {
  for (int order : {0, 1}) {
    std::vector<std::pair<double, double>> points;
    for (const auto& [key, figures] : reporter.by_rings_and_order)
      if (key.second == order) points.emplace_back(key.first, figures.cpu_ms);
    if (points.size() < 2) continue;
    std::printf("plan time with the ordering %s: ~ rings^%.2f over %g..%g rings; between neighbouring counts:",
                order ? "on " : "off", scara::testing::growth_exponent(points), points.front().first, points.back().first);
    for (std::size_t k = 1; k < points.size(); ++k)
      std::printf(" %g-%g ^%.2f", points[k - 1].first, points[k].first, scara::testing::growth_exponent({points[k - 1], points[k]}));
    std::printf("\n");
  }
  std::printf("%8s %14s %14s %14s %14s\n", "rings", "cpu_off_ms", "cpu_on_ms", "penup_off_s", "penup_on_s");
  for (const auto& [key, figures] : reporter.by_rings_and_order) {
    if (key.second != 1) continue;
    const auto off = reporter.by_rings_and_order.find({key.first, 0});
    if (off == reporter.by_rings_and_order.end()) continue;
    std::printf("%8d %14.1f %14.1f %14.2f %14.2f\n", key.first, off->second.cpu_ms, figures.cpu_ms, off->second.penup_s,
                figures.penup_s);
  }
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  RingsReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  print_growth(reporter);
  return 0;
}
