// The outline stage: the mapping, orientation, simplification, horizon and calibrated area.
#include <gtest/gtest.h>

#include "compiler/outline/outlines_mm.hpp"
#include "compiler/outline/strokes_mm.hpp"
#include "geometry/ring_ops.hpp"

namespace scara::compiler {
namespace {

// x_mm = 0.5 y_px + 10, y_mm = 0.5 x_px + 20: the paper's axis swap, a mirror.
Calibration swapped_axes() {
  Calibration c;
  c.px_to_mm = {0, 0.5, 10, 0.5, 0, 20, 0, 0, 1};
  return c;
}

RingPx square_px(double x0, double y0, double side) {
  return {{{x0, y0}, {x0 + side, y0}, {x0 + side, y0 + side}, {x0, y0 + side}}};
}

OutlinesPx one_square_with_a_hole() {
  OutlinesPx o;
  ShapePx shape{square_px(100, 100, 80), {square_px(120, 120, 20)}};
  o.shapes_ideal_px = {shape};
  shape.outer.points[0].x_px += 0.25;  // the photo's px differ from the ideal ones (a lens)
  o.shapes_px = {shape};
  o.report.notes.push_back("from vision");
  return o;
}

TEST(OutlinesToMm, MapsEveryVertexOrientsAndKeepsThePhotosPx) {
  const auto r = outlines_to_mm(one_square_with_a_hole(), swapped_axes(), std::nullopt, 0.05);
  ASSERT_TRUE(r) << r.error().message;
  ASSERT_EQ(r->shapes_mm.size(), 1u);
  const geometry::ShapeMm& s = r->shapes_mm[0];
  EXPECT_TRUE(geometry::is_oriented(s));  // the mirror reversed both rings: put back
  ASSERT_EQ(s.outer.points.size(), 4u);
  ASSERT_EQ(s.holes.size(), 1u);
  EXPECT_NEAR(geometry::signed_area_mm2(s.outer), 40.0 * 40.0, 1e-9);
  EXPECT_NEAR(geometry::signed_area_mm2(s.holes[0]), -10.0 * 10.0, 1e-9);
  for (const geometry::PointMm& p : s.outer.points) {
    EXPECT_TRUE(p.x_mm == 60 || p.x_mm == 100) << p.x_mm;  // y_px 100 or 180
    EXPECT_TRUE(p.y_mm == 70 || p.y_mm == 110) << p.y_mm;  // x_px 100 or 180
  }
  ASSERT_EQ(r->shapes_px.size(), 1u);
  EXPECT_EQ(r->shapes_px[0].outer.points[0].x_px, 100.25);
  ASSERT_EQ(r->report.notes.size(), 1u);
  EXPECT_EQ(r->report.notes[0], "from vision");
  EXPECT_TRUE(r->report.checks.empty());
}

TEST(OutlinesToMm, RefusesAnOutlineBehindTheHorizon) {
  Calibration c;
  c.model = PlaneModel::kHomography;
  c.px_to_mm = {1, 0, 0, 0, 1, 0, 0, -0.01, 1};  // w = 1 - 0.01 y_px: the horizon at y 100 px
  OutlinesPx o;
  o.shapes_ideal_px = {ShapePx{square_px(10, 10, 20), {}}, ShapePx{square_px(10, 90, 20), {}}};
  o.shapes_px = o.shapes_ideal_px;
  const auto r = outlines_to_mm(o, c, std::nullopt, 0);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().kind, VisionFailure::Kind::kBadMapping);
  EXPECT_EQ(r.error().object, 2);
  EXPECT_FALSE(px_to_mm_in_reach(c, square_px(10, 90, 20).points));
  EXPECT_TRUE(px_to_mm_in_reach(c, square_px(10, 10, 20).points));
}

TEST(OutlinesToMm, ChecksOutlinesBeyondTheCalibratedArea) {
  Calibration c = swapped_axes();
  c.area_mm = std::array<double, 4>{50, 60, 90, 120};  // the square's x reaches 100 mm
  const auto r = outlines_to_mm(one_square_with_a_hole(), c, std::nullopt, 0.05);
  ASSERT_TRUE(r);
  ASSERT_EQ(r->report.checks.size(), 1u);
  EXPECT_NE(r->report.checks[0].find("1 of 1 outlines reach outside the area the calibration covers (x 50.0..90.0, y 60.0..120.0 mm), up to 10.0 mm"),
            std::string::npos)
      << r->report.checks[0];
}

TEST(OutlinesToMm, CentrelinesBecomeShapesOrOpenPathsAfterSimplification) {
  OutlinesPx o;
  o.centerlines = true;
  o.junction_count = 3;
  StrokePx loop;  // a closed square stroke with a midpoint on each side: 4 corners stay
  loop.points = {{100, 100}, {140, 100}, {180, 100}, {180, 140}, {180, 180}, {140, 180}, {100, 180}, {100, 140}};
  loop.width_px.assign(loop.points.size(), 2);
  loop.closed = true;
  StrokePx line;  // a straight open stroke: its two ends stay
  line.points = {{10, 10}, {20, 10}, {30, 10}};
  line.width_px.assign(line.points.size(), 2);
  o.strokes = {loop, line};
  const auto r = outlines_to_mm(o, swapped_axes(), std::nullopt, 0.05);
  ASSERT_TRUE(r) << r.error().message;
  ASSERT_EQ(r->shapes_mm.size(), 1u);
  EXPECT_EQ(r->shapes_mm[0].outer.points.size(), 4u);
  EXPECT_TRUE(geometry::is_oriented(r->shapes_mm[0]));
  ASSERT_EQ(r->open_paths_mm.size(), 1u);
  EXPECT_EQ(r->open_paths_mm[0].size(), 2u);
  EXPECT_EQ(r->open_paths_px[0].size(), 3u);  // the photo's px as found
  EXPECT_EQ(r->report.objects_found, 2);
  ASSERT_EQ(r->report.notes.size(), 1u);
  EXPECT_EQ(r->report.notes[0], "1 open and 1 closed strokes, 3 junctions");
}

TEST(StrokesToMm, WidthsScaleWithThePixelAcrossTheStroke) {
  StrokePx s;
  s.points = {{10, 10}, {20, 10}};
  s.width_px = {2, 4};
  const auto mm = strokes_to_mm({s}, swapped_axes(), std::nullopt);
  ASSERT_EQ(mm.size(), 1u);
  EXPECT_DOUBLE_EQ(mm[0].width_mm[0], 1.0);
  EXPECT_DOUBLE_EQ(mm[0].width_mm[1], 2.0);
  EXPECT_DOUBLE_EQ(mm[0].points[1].x_mm, 15.0);
  EXPECT_DOUBLE_EQ(mm[0].points[1].y_mm, 30.0);
}

}  // namespace
}  // namespace scara::compiler
