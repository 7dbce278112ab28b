#include "compiler/planning/time_optimal.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace scara::compiler {
namespace {

MotionLimits limits(double v, double a) {
  MotionLimits m;
  m.velocity.fill(v);
  m.acceleration.fill(a);
  return m;
}

TEST(LineProfile, TrapezoidAndTriangleMatchHandComputedTimes) {
  // theta2 moves 1 rad at 2 rad/s, 4 rad/s^2: ramps 0.5 s (0.5 rad), no cruise -> triangle 1.0 s.
  LineProfile p = line_profile({0, 1, 0, 0}, limits(2, 4));
  EXPECT_NEAR(p.duration_s(), 1.0, 1e-12);
  // 3 rad: ramps 0.5 s each (1 rad together), cruise 2 rad at 2 rad/s = 1 s -> 2 s.
  p = line_profile({0, 3, 0, 0}, limits(2, 4));
  EXPECT_NEAR(p.duration_s(), 2.0, 1e-12);
  EXPECT_NEAR(p.s_at(0.5), 0.5 / 3, 1e-12);
  EXPECT_NEAR(p.s_at(1.0), 1.5 / 3, 1e-12);
  EXPECT_DOUBLE_EQ(p.s_at(2.0), 1.0);
  // The slower of two joints sets the pace.
  p = line_profile({0, 3, -6, 0}, limits(2, 4));
  EXPECT_NEAR(p.duration_s(), 6.0 / 2 + 2.0 / 4, 1e-12);
  EXPECT_EQ(line_profile({0, 0, 0, 0}, limits(2, 4)).duration_s(), 0.0);
}

// A straight path with constant dq/ds: the timing must equal the trapezoid of the line.
TEST(TimeOptimalTiming, ConstantDerivativeMatchesTheTrapezoid) {
  std::vector<PathGridPoint> grid;
  const int n = 2000;
  for (int i = 0; i <= n; ++i) grid.push_back({.s = 3.0 * i / n, .dq = {0, 1, 0, 0}, .ddq = {}});
  auto t = time_optimal_timing(grid, limits(2, 4), 1e9);
  ASSERT_TRUE(t);
  EXPECT_NEAR(t->duration_s(), 2.0, 1e-3);
  // A path-speed limit of 1 unit/s dominates: 3 s cruise + 2 ramps of 0.25 s, minus the overlap.
  t = time_optimal_timing(grid, limits(2, 4), 1.0);
  ASSERT_TRUE(t);
  EXPECT_NEAR(t->duration_s(), 3.0 / 1.0 + 1.0 / 4, 1e-3);
}

// Random curved paths: the timing obeys every limit at every grid point and interval end.
TEST(TimeOptimalTiming, RandomPathsRespectLimitsAtBothEndsOfEveryInterval) {
  std::mt19937_64 rng(20261213);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 50; ++trial) {
    std::array<double, 4> a0{}, a1{}, w{};
    for (std::size_t j = 0; j < 4; ++j) a0[j] = u(rng), a1[j] = u(rng), w[j] = 3 * u(rng);
    std::vector<PathGridPoint> grid;
    const int n = 400;
    for (int i = 0; i <= n; ++i) {
      const double s = 2.0 * i / n;
      PathGridPoint g{.s = s, .dq = {}, .ddq = {}};
      for (std::size_t j = 0; j < 4; ++j) {
        g.dq[j] = a0[j] + a1[j] * std::sin(w[j] * s);
        g.ddq[j] = a1[j] * w[j] * std::cos(w[j] * s);
      }
      grid.push_back(g);
    }
    const MotionLimits lim = limits(1.5, 3.0);
    auto t = time_optimal_timing(grid, lim, 2.0);
    ASSERT_TRUE(t);
    EXPECT_EQ(t->x.front(), 0.0);
    EXPECT_EQ(t->x.back(), 0.0);
    for (int i = 0; i < n; ++i) {
      const double ds = grid[i + 1].s - grid[i].s;
      const double uu = (t->x[i + 1] - t->x[i]) / (2 * ds);
      EXPECT_LE(t->x[i], 4.0 * (1 + 1e-9));
      for (std::size_t j = 0; j < 4; ++j) {
        EXPECT_LE(std::abs(grid[i].dq[j]) * std::sqrt(t->x[i]), 1.5 * (1 + 1e-9));
        EXPECT_LE(std::abs(grid[i].dq[j] * uu + grid[i].ddq[j] * t->x[i]), 3.0 * (1 + 1e-6));
        EXPECT_LE(std::abs(grid[i + 1].dq[j] * uu + grid[i + 1].ddq[j] * t->x[i + 1]), 3.0 * (1 + 1e-6));
      }
    }
  }
}

}  // namespace
}  // namespace scara::compiler
