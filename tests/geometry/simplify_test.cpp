#include "geometry/simplify.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "geometry/ring_ops.hpp"

namespace scara::geometry {
namespace {

RingMm noisy_circle(double cx, double cy, double r, int n, double noise, unsigned seed, bool ccw) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-noise, noise);
  RingMm ring;
  for (int i = 0; i < n; ++i) {
    const double a = (ccw ? 1 : -1) * 2 * std::numbers::pi * i / n;
    const double rr = r + jitter(rng);
    ring.points.push_back({cx + rr * std::cos(a), cy + rr * std::sin(a)});
  }
  return ring;
}

TEST(Simplify, StaysWithinToleranceAndRemovesVertices) {
  const std::vector<ShapeMm> in{{noisy_circle(0, 0, 20, 800, 0.01, 7, true), {noisy_circle(0, 0, 8, 400, 0.01, 8, false)}}};
  const auto out = simplify(in, 0.05);
  ASSERT_EQ(out.size(), 1u);
  ASSERT_EQ(out[0].holes.size(), 1u);
  EXPECT_LT(out[0].outer.points.size(), 200u);
  EXPECT_LT(out[0].holes[0].points.size(), 150u);
  EXPECT_TRUE(is_oriented(out[0]));
  // Every original vertex within the tolerance of the simplified outline.
  const BoundaryDistance d = boundary_distance(in, out, 1.0);
  EXPECT_LE(d.max_mm, 0.05 + 1e-9);
}

TEST(Simplify, ZeroToleranceOnlyOrients) {
  ShapeMm shape{{{{0, 0}, {0, 10}, {10, 10}, {10, 0}}}, {}};  // CW outer
  const auto out = simplify({shape}, 0);
  EXPECT_EQ(out[0].outer.points.size(), 4u);
  EXPECT_TRUE(is_oriented(out[0]));
}

// Outer top edge bulges up by 0.04 mm at x = 10; removing that vertex is within the
// 0.05 mm tolerance, but a hole vertex sits at y = 10.01, so removing it would make the
// rings cross. Without the hole the vertex goes, with it the vertex must stay.
TEST(Simplify, KeepsRingsFromCrossing) {
  const RingMm outer{{{0, 0}, {20, 0}, {20, 10}, {10, 10.04}, {0, 10}}};
  const RingMm hole{{{9.5, 9.0}, {10, 10.01}, {10.5, 9.0}}};
  const auto alone = simplify({ShapeMm{outer, {}}}, 0.05);
  EXPECT_EQ(alone[0].outer.points.size(), 4u) << "control: the bulge vertex is removable on its own";

  const auto out = simplify({ShapeMm{outer, {hole}}}, 0.05);
  ASSERT_EQ(out[0].holes.size(), 1u);
  EXPECT_EQ(out[0].outer.points.size(), 5u);
  EXPECT_TRUE(rings_disjoint(out[0].outer, out[0].holes[0]));
  for (const PointMm& p : out[0].holes[0].points) EXPECT_TRUE(contains(out[0].outer, p));
  EXPECT_FALSE(find_self_intersection(out[0].outer).has_value());
}

TEST(Simplify, SeparateShapesDoNotCross) {
  // Two zigzag rings 0.03 mm apart: simplification must keep them disjoint.
  RingMm a, b;
  for (int i = 0; i <= 100; ++i) a.points.push_back({i * 0.2, (i % 2) * 0.04});
  a.points.push_back({20, -5});
  a.points.push_back({0, -5});
  for (int i = 100; i >= 0; --i) b.points.push_back({i * 0.2, 0.07 + (i % 2) * 0.04});
  b.points.insert(b.points.begin(), {20, 5});
  b.points.push_back({0, 5});
  std::reverse(b.points.begin(), b.points.end());
  const std::vector<ShapeMm> in{oriented({a, {}}), oriented({b, {}})};
  ASSERT_TRUE(rings_disjoint(in[0].outer, in[1].outer));
  const auto out = simplify(in, 0.05);
  EXPECT_LT(out[0].outer.points.size(), a.points.size());
  EXPECT_TRUE(rings_disjoint(out[0].outer, out[1].outer));
  EXPECT_FALSE(find_self_intersection(out[0].outer).has_value());
  EXPECT_FALSE(find_self_intersection(out[1].outer).has_value());
}

}  // namespace
}  // namespace scara::geometry
