// The centerline compile mode on the line-art scene: single strokes at the pen's centre, each
// drawn once (no double outline), the crossing and the tee kept apart.
#include <gtest/gtest.h>

#include <cmath>

#include "after_photo.hpp"
#include "compiler/planning/plan.hpp"
#include "compiler/verify/segment_index.hpp"
#include "compiler/outline/outlines_mm.hpp"
#include "robot/description_yaml.hpp"

namespace scara::testing {
namespace {

using compiler::verify::SegmentIndex;
using compiler::verify::SegmentMm;

struct Result {
  SyntheticScene scene;
  compiler::ContourResult contours;
};

const Result& centerlines() {
  static const Result r = [] {
    Result x{line_art_scene(), {}};
    compiler::VisionOptions o;
    o.outline = compiler::OutlineMode::kCenterline;
    auto c = compiler::extract_outlines(render(x.scene), truth_calibration(x.scene), std::nullopt, o);
    EXPECT_TRUE(c) << (c ? "" : c.error().message);
    x.contours = *c;
    return x;
  }();
  return r;
}

// The truth strokes, each open end lengthened by half the pen's width (where the ink ends).
SegmentIndex truth_index(const SyntheticScene& scene) {
  std::vector<SegmentMm> segments;
  for (auto t : scene.pen_strokes_mm) {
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
  return SegmentIndex(segments);
}

TEST(CenterlineMode, SixOpenStrokesAndOneClosed) {
  const auto& c = centerlines().contours;
  EXPECT_EQ(c.open_paths_mm.size(), 6u);  // wave, two crossing lines, tee's bar and stem, zigzag
  ASSERT_EQ(c.shapes_mm.size(), 1u);      // the circle
  EXPECT_TRUE(c.shapes_mm[0].holes.empty());
}

TEST(CenterlineMode, StrokesLieOnThePensCentre) {
  const auto& r = centerlines();
  const SegmentIndex truth = truth_index(r.scene);
  double worst = 0;
  auto check = [&](const std::vector<geometry::PointMm>& path) {
    for (std::size_t i = 0; i + 1 < path.size(); ++i)
      for (int k = 0; k <= 10; ++k) {  // along every edge: simplification keeps it within its tolerance
        const double t = k / 10.0;
        const geometry::PointMm p{path[i].x_mm + t * (path[i + 1].x_mm - path[i].x_mm), path[i].y_mm + t * (path[i + 1].y_mm - path[i].y_mm)};
        worst = std::max(worst, truth.nearest(p)->distance_mm);
      }
  };
  for (const auto& p : r.contours.open_paths_mm) check(p);
  auto ring = r.contours.shapes_mm[0].outer.points;
  ring.push_back(ring.front());
  check(ring);
  std::printf("centerline to truth: max %.3f mm\n", worst);
  EXPECT_LE(worst, 0.2);
}

TEST(CenterlineMode, EveryStrokeIsCoveredOnce) {
  const auto& r = centerlines();
  std::vector<SegmentMm> found;
  for (const auto& p : r.contours.open_paths_mm)
    for (std::size_t i = 0; i + 1 < p.size(); ++i) found.push_back({p[i], p[i + 1]});
  const auto& ring = r.contours.shapes_mm[0].outer.points;
  for (std::size_t i = 0; i < ring.size(); ++i) found.push_back({ring[i], ring[(i + 1) % ring.size()]});
  const SegmentIndex index(found);
  double worst = 0;
  for (const auto& t : r.scene.pen_strokes_mm)
    for (std::size_t i = 0; i + 1 < t.points.size(); ++i)
      for (int k = 0; k <= 20; ++k) {
        const double f = k / 20.0;
        const geometry::PointMm p{t.points[i].x_mm + f * (t.points[i + 1].x_mm - t.points[i].x_mm),
                                  t.points[i].y_mm + f * (t.points[i + 1].y_mm - t.points[i].y_mm)};
        worst = std::max(worst, index.nearest(p)->distance_mm);
      }
  std::printf("truth to centerline: max %.3f mm\n", worst);
  EXPECT_LE(worst, 0.2);
  // Drawn once: the program's drawn length is the strokes' length (plus the ink's caps), not twice it.
  double truth_length = 0;
  int ends = 0;
  for (const auto& t : r.scene.pen_strokes_mm) {
    for (std::size_t i = 0; i + 1 < t.points.size(); ++i)
      truth_length += std::hypot(t.points[i + 1].x_mm - t.points[i].x_mm, t.points[i + 1].y_mm - t.points[i].y_mm);
    if (t.closed) truth_length += std::hypot(t.points.front().x_mm - t.points.back().x_mm, t.points.front().y_mm - t.points.back().y_mm);
    else ends += 2;
  }
  const auto robot = *robot::load_robot_description(SCARA_SAMPLES_DIR "/robot/scara.yaml");
  auto plan = compiler::plan_program(robot, r.contours.shapes_mm, r.contours.open_paths_mm, compiler::PlanOptions{});
  ASSERT_TRUE(plan) << plan.error().describe();
  // The tee's stem ends on the bar instead of crossing it: no cap there (one end fewer).
  const double expected = truth_length + (ends - 1) * 0.4;
  std::printf("drawn %.2f mm, truth %.2f mm + caps = %.2f mm\n", plan->summary.drawn_length_mm, truth_length, expected);
  EXPECT_NEAR(plan->summary.drawn_length_mm, expected, 0.01 * expected);
}

}  // namespace
}  // namespace scara::testing
