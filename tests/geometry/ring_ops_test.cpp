#include "geometry/ring_ops.hpp"

#include <gtest/gtest.h>

namespace scara::geometry {
namespace {

RingMm square(double x0, double y0, double side) {
  return {{{x0, y0}, {x0 + side, y0}, {x0 + side, y0 + side}, {x0, y0 + side}}};
}

TEST(RingOps, SignedAreaFollowsOrientation) {
  RingMm ccw = square(0, 0, 10);
  EXPECT_DOUBLE_EQ(signed_area_mm2(ccw), 100.0);
  std::reverse(ccw.points.begin(), ccw.points.end());
  EXPECT_DOUBLE_EQ(signed_area_mm2(ccw), -100.0);
  EXPECT_DOUBLE_EQ(perimeter_mm(ccw), 40.0);
}

TEST(RingOps, OrientedMakesOuterCcwAndHolesCw) {
  ShapeMm shape{square(0, 0, 10), {square(2, 2, 3)}};  // hole given CCW: wrong
  std::reverse(shape.outer.points.begin(), shape.outer.points.end());  // outer CW: wrong
  EXPECT_FALSE(is_oriented(shape));
  const ShapeMm fixed = oriented(shape);
  EXPECT_TRUE(is_oriented(fixed));
  EXPECT_GT(signed_area_mm2(fixed.outer), 0);
  EXPECT_LT(signed_area_mm2(fixed.holes[0]), 0);
  EXPECT_DOUBLE_EQ(area_mm2(fixed), 91.0);
}

TEST(RingOps, SelfIntersectionFound) {
  const RingMm bowtie{{{0, 0}, {10, 10}, {10, 0}, {0, 10}}};
  EXPECT_TRUE(find_self_intersection(bowtie).has_value());
  EXPECT_FALSE(find_self_intersection(square(0, 0, 1)).has_value());
  const RingMm folded{{{0, 0}, {10, 0}, {5, 0}, {5, 5}}};  // edge folds back on itself
  EXPECT_TRUE(find_self_intersection(folded).has_value());
}

TEST(RingOps, ContainsAndDistance) {
  const RingMm s = square(0, 0, 10);
  EXPECT_TRUE(contains(s, {5, 5}));
  EXPECT_FALSE(contains(s, {15, 5}));
  EXPECT_NEAR(distance_to_boundary_mm({ShapeMm{s, {}}}, {5, 3}), 3.0, 1e-12);
  EXPECT_TRUE(rings_disjoint(s, square(2, 2, 3)));
  EXPECT_FALSE(rings_disjoint(s, square(8, 8, 5)));
}

TEST(RingOps, BoundaryDistanceBetweenConcentricSquares) {
  const std::vector<ShapeMm> a{{square(0, 0, 10), {}}};
  const std::vector<ShapeMm> b{{square(-0.5, -0.5, 11), {}}};
  const BoundaryDistance d = boundary_distance(a, b, 0.1);
  EXPECT_NEAR(d.rms_mm, 0.5, 1e-9);
  EXPECT_NEAR(d.max_mm, 0.5, 1e-9);
  EXPECT_GT(d.samples, 390u);
}

}  // namespace
}  // namespace scara::geometry
