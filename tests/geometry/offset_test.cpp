#include "geometry/offset.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "geometry/ring_ops.hpp"

namespace scara::geometry {
namespace {

constexpr double kPi = std::numbers::pi;

RingMm rect(double x0, double y0, double x1, double y1) { return {{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}}; }
RingMm cw(RingMm r) {
  std::reverse(r.points.begin(), r.points.end());
  return r;
}

TEST(Offset, OutwardGivesRoundCorners) {
  const auto r = offset({ShapeMm{rect(0, 0, 10, 10), {}}}, 1.0);
  ASSERT_EQ(r.shapes.size(), 1u);
  EXPECT_TRUE(r.vanished.empty());
  EXPECT_TRUE(is_oriented(r.shapes[0]));
  // Minkowski sum of a square with a disc: 100 + 4·10·1 + π, less at most the chords'
  // sagitta (arc tolerance 0.01 mm) along the 2π mm of arcs.
  const double area = area_mm2(r.shapes[0]);
  EXPECT_LE(area, 140 + kPi + 1e-9);
  EXPECT_GE(area, 140 + kPi - 2 * kPi * kDefaultArcToleranceMm);
  // Every vertex exactly one radius from the square (round, not mitred: a mitre corner would be at √2).
  for (const PointMm& p : r.shapes[0].outer.points)
    EXPECT_NEAR(distance_to_boundary_mm({ShapeMm{rect(0, 0, 10, 10), {}}}, p), 1.0, 0.011);
}

TEST(Offset, OutwardShrinksHoles) {
  const auto r = offset({ShapeMm{rect(0, 0, 20, 20), {cw(rect(7, 7, 13, 13))}}}, 1.0);
  ASSERT_EQ(r.shapes.size(), 1u);
  ASSERT_EQ(r.shapes[0].holes.size(), 1u);
  EXPECT_NEAR(std::abs(signed_area_mm2(r.shapes[0].holes[0])), 16.0, 1e-6);  // 6x6 -> 4x4, sharp inside
  EXPECT_TRUE(is_oriented(r.shapes[0]));
}

TEST(Offset, HoleNarrowerThanTheToolIsReported) {
  const auto r = offset({ShapeMm{rect(0, 0, 20, 20), {cw(rect(5, 5, 6, 6)), cw(rect(10, 10, 16, 16))}}}, 1.0);
  ASSERT_EQ(r.shapes.size(), 1u);
  EXPECT_EQ(r.shapes[0].holes.size(), 1u);
  ASSERT_EQ(r.vanished.size(), 1u);
  EXPECT_EQ(r.vanished[0].shape, 0u);
  EXPECT_EQ(r.vanished[0].hole, 0);
  EXPECT_NE(r.vanished[0].reason.find("narrower"), std::string::npos);
}

TEST(Offset, InwardShrinksOuterAndGrowsHolesRound) {
  const auto r = offset({ShapeMm{rect(0, 0, 20, 20), {cw(rect(8, 8, 12, 12))}}}, -1.0);
  ASSERT_EQ(r.shapes.size(), 1u);
  ASSERT_EQ(r.shapes[0].holes.size(), 1u);
  EXPECT_TRUE(r.vanished.empty());
  EXPECT_TRUE(is_oriented(r.shapes[0]));
  EXPECT_NEAR(std::abs(signed_area_mm2(r.shapes[0].outer)), 324.0, 1e-6);
  const double hole_area = std::abs(signed_area_mm2(r.shapes[0].holes[0]));
  EXPECT_LE(hole_area, 16 + 16 + kPi + 1e-9);
  EXPECT_GE(hole_area, 16 + 16 + kPi - 2 * kPi * kDefaultArcToleranceMm);
}

TEST(Offset, OuterThatVanishesIsReported) {
  const auto r = offset({ShapeMm{rect(0, 0, 1.5, 10), {}}, ShapeMm{rect(5, 0, 15, 10), {}}}, -1.0);
  ASSERT_EQ(r.shapes.size(), 1u);
  EXPECT_EQ(r.source_shape[0], 1u);
  ASSERT_EQ(r.vanished.size(), 1u);
  EXPECT_EQ(r.vanished[0].shape, 0u);
  EXPECT_EQ(r.vanished[0].hole, -1);
}

TEST(Offset, InwardSplitIsReported) {
  // Two 10x10 squares joined by a 1 mm wide bar.
  const RingMm dumbbell{{{0, 0}, {10, 0}, {10, 4.5}, {15, 4.5}, {15, 0}, {25, 0}, {25, 10}, {15, 10}, {15, 5.5}, {10, 5.5}, {10, 10}, {0, 10}}};
  const auto r = offset({ShapeMm{dumbbell, {}}}, -1.0);
  EXPECT_EQ(r.shapes.size(), 2u);
  ASSERT_EQ(r.split_shapes.size(), 1u);
  EXPECT_EQ(r.split_shapes[0], 0u);
}

TEST(Offset, HoleMergingWithTheOutsideIsReported) {
  const auto r = offset({ShapeMm{rect(0, 0, 20, 20), {cw(rect(1.5, 8, 4, 12))}}}, -1.0);
  ASSERT_EQ(r.shapes.size(), 1u);
  EXPECT_TRUE(r.shapes[0].holes.empty());
  ASSERT_EQ(r.vanished.size(), 1u);
  EXPECT_EQ(r.vanished[0].hole, 0);
  EXPECT_NE(r.vanished[0].reason.find("outer boundary"), std::string::npos);
}

TEST(Offset, ZeroRadiusKeepsTheShape) {
  const auto r = offset({ShapeMm{cw(rect(0, 0, 3, 3)), {}}}, 0.0);
  ASSERT_EQ(r.shapes.size(), 1u);
  EXPECT_TRUE(is_oriented(r.shapes[0]));
  EXPECT_DOUBLE_EQ(area_mm2(r.shapes[0]), 9.0);
}

}  // namespace
}  // namespace scara::geometry
