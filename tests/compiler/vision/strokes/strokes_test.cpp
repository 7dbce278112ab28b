// The stroke finder on rendered lines of known centre and width (1 mm = 1 px in these scenes).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "compiler/verify/segment_index.hpp"
#include "compiler/vision/strokes/strokes.hpp"
#include "synthetic_photo.hpp"

namespace scara::testing {
namespace {

using compiler::find_strokes;
using compiler::StrokeEnd;
using compiler::StrokePx;

cv::Mat draw(const std::vector<PenStrokeMm>& strokes, double blur_px = 0.7) {
  SyntheticScene scene;
  scene.width_px = 160;
  scene.height_px = 120;
  scene.mm_to_px = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  scene.ground_level = 200;
  scene.object_level = 40;
  scene.blur_sigma_px = blur_px;
  scene.noise_sigma = 2;
  scene.jpeg_quality = 92;
  scene.pen_strokes_mm = strokes;
  return render(scene);
}

// Largest distance from the stroke's points to the true polylines, whose open ends are
// lengthened by half the pen's width (where the ink ends).
double worst_distance(const StrokePx& s, const std::vector<PenStrokeMm>& truth) {
  std::vector<compiler::verify::SegmentMm> segments;
  for (auto t : truth) {
    if (!t.closed) {
      auto lengthen = [&](geometry::PointMm& end, geometry::PointMm next) {
        const double l = std::hypot(end.x_mm - next.x_mm, end.y_mm - next.y_mm);
        end = {end.x_mm + (end.x_mm - next.x_mm) / l * t.width_mm / 2, end.y_mm + (end.y_mm - next.y_mm) / l * t.width_mm / 2};
      };
      lengthen(t.points.front(), t.points[1]);
      lengthen(t.points.back(), t.points[t.points.size() - 2]);
    }
    for (std::size_t i = 0; i + 1 < t.points.size(); ++i) segments.push_back({t.points[i], t.points[i + 1]});
    if (t.closed) segments.push_back({t.points.back(), t.points.front()});
  }
  const compiler::verify::SegmentIndex index(segments);
  double worst = 0;
  for (const auto& p : s.points) worst = std::max(worst, index.nearest({p.x_px, p.y_px})->distance_mm);
  return worst;
}

double median_width(const StrokePx& s) {
  std::vector<double> w = s.width_px;
  std::nth_element(w.begin(), w.begin() + static_cast<std::ptrdiff_t>(w.size() / 2), w.end());
  return w[w.size() / 2];
}

class Widths : public ::testing::TestWithParam<double> {};

TEST_P(Widths, StraightLineCentreEndsAndWidth) {
  const double w = GetParam();
  const std::vector<PenStrokeMm> truth = {{{{20.3, 30.6}, {130.7, 85.2}}, false, w}};
  const auto r = find_strokes(draw(truth), {});
  ASSERT_TRUE(r) << r.error().message;
  ASSERT_EQ(r->strokes.size(), 1u);
  const StrokePx& s = r->strokes[0];
  EXPECT_FALSE(s.closed);
  EXPECT_EQ(s.start, StrokeEnd::kFree);
  EXPECT_EQ(s.end, StrokeEnd::kFree);
  EXPECT_LE(worst_distance(s, truth), 0.12);
  // The ink ends half a width beyond the pen's centre path.
  const double ux = (130.7 - 20.3) / std::hypot(110.4, 54.6), uy = 54.6 / std::hypot(110.4, 54.6);
  EXPECT_NEAR(std::hypot(s.points.front().x_px - (20.3 - ux * w / 2), s.points.front().y_px - (30.6 - uy * w / 2)), 0, 0.5);
  EXPECT_NEAR(std::hypot(s.points.back().x_px - (130.7 + ux * w / 2), s.points.back().y_px - (85.2 + uy * w / 2)), 0, 0.5);
  if (w >= 3) {  // thinner lines are blurred below the ink's darkness, which makes them look wider (2 px: +25 %)
    EXPECT_NEAR(median_width(s), w, 0.2 * w);
  }
}
INSTANTIATE_TEST_SUITE_P(Pens, Widths, ::testing::Values(1.0, 2.0, 3.0));

TEST(Strokes, CrossingGivesTwoStrokesThroughOneJunction) {
  const std::vector<PenStrokeMm> truth = {{{{30, 30}, {120, 90}}, false, 2}, {{{30, 90}, {120, 30}}, false, 2}};
  const auto r = find_strokes(draw(truth), {});
  ASSERT_TRUE(r) << r.error().message;
  ASSERT_EQ(r->strokes.size(), 2u);
  ASSERT_EQ(r->junctions.size(), 1u);
  EXPECT_EQ(r->junctions[0].degree, 4);
  EXPECT_NEAR(r->junctions[0].p_img_px.x_px, 75, 0.25);
  EXPECT_NEAR(r->junctions[0].p_img_px.y_px, 60, 0.25);
  for (const auto& s : r->strokes) {
    EXPECT_EQ(s.start, StrokeEnd::kFree);
    EXPECT_EQ(s.end, StrokeEnd::kFree);
    EXPECT_LE(worst_distance(s, truth), 0.25);
  }
}

// A calibration mark drawn small: the left and top arms reach 7 px from the crossing (the ink
// a pen's half width more). A short arm is no whisker: both strokes run through the crossing
// from free end to free end.
TEST(Strokes, ACrossWithShortArmsKeepsThemAll) {
  const std::vector<PenStrokeMm> truth = {{{{73, 60}, {100, 60}}, false, 2}, {{{80, 53}, {80, 85}}, false, 2}};
  const auto r = find_strokes(draw(truth), {});
  ASSERT_TRUE(r) << r.error().message;
  ASSERT_EQ(r->strokes.size(), 2u);
  ASSERT_EQ(r->junctions.size(), 1u);
  EXPECT_EQ(r->junctions[0].degree, 4);
  EXPECT_NEAR(r->junctions[0].p_img_px.x_px, 80, 0.3);
  EXPECT_NEAR(r->junctions[0].p_img_px.y_px, 60, 0.3);
  for (const auto& s : r->strokes) {
    EXPECT_EQ(s.start, StrokeEnd::kFree);
    EXPECT_EQ(s.end, StrokeEnd::kFree);
    EXPECT_LE(worst_distance(s, truth), 0.3);
  }
}

TEST(Strokes, TeeJunctionEndsOneStrokeOnTheOther) {
  const std::vector<PenStrokeMm> truth = {{{{20, 40}, {140, 40}}, false, 2}, {{{80, 40}, {80, 100}}, false, 2}};
  const auto r = find_strokes(draw(truth), {});
  ASSERT_TRUE(r) << r.error().message;
  ASSERT_EQ(r->strokes.size(), 2u);
  ASSERT_EQ(r->junctions.size(), 1u);
  EXPECT_EQ(r->junctions[0].degree, 3);
  EXPECT_NEAR(r->junctions[0].p_img_px.x_px, 80, 0.3);
  EXPECT_NEAR(r->junctions[0].p_img_px.y_px, 40, 0.3);
  int ending_at_junction = 0;
  for (const auto& s : r->strokes) {
    ending_at_junction += (s.start == StrokeEnd::kJunction) + (s.end == StrokeEnd::kJunction);
    EXPECT_LE(worst_distance(s, truth), 0.3);
  }
  EXPECT_EQ(ending_at_junction, 1);
}

TEST(Strokes, CircleIsOneClosedStroke) {
  PenStrokeMm circle{{}, true, 1.5};
  for (int i = 0; i < 360; ++i)
    circle.points.push_back({80 + 35 * std::cos(i * std::numbers::pi / 180), 60 + 35 * std::sin(i * std::numbers::pi / 180)});
  const auto r = find_strokes(draw({circle}), {});
  ASSERT_TRUE(r) << r.error().message;
  ASSERT_EQ(r->strokes.size(), 1u);
  EXPECT_TRUE(r->strokes[0].closed);
  EXPECT_LE(worst_distance(r->strokes[0], {circle}), 0.12);
}

TEST(Strokes, BlankImageIsAFailure) {
  const auto r = find_strokes(draw({}), {});
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("no stroke"), std::string::npos);
}

TEST(Strokes, SameImageSameStrokes) {
  const std::vector<PenStrokeMm> truth = {{{{30, 30}, {120, 90}}, false, 2}, {{{30, 90}, {120, 30}}, false, 2}};
  const cv::Mat image = draw(truth);
  const auto a = find_strokes(image, {}), b = find_strokes(image, {});
  ASSERT_TRUE(a && b);
  ASSERT_EQ(a->strokes.size(), b->strokes.size());
  for (std::size_t i = 0; i < a->strokes.size(); ++i) {
    ASSERT_EQ(a->strokes[i].points.size(), b->strokes[i].points.size());
    for (std::size_t k = 0; k < a->strokes[i].points.size(); ++k) EXPECT_EQ(a->strokes[i].points[k].x_px, b->strokes[i].points[k].x_px);
  }
}

}  // namespace
}  // namespace scara::testing
