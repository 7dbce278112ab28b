// Outline geometry: orientation, sub-pixel accuracy, Harris mode, samples, CSV output.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include <fstream>
#include <numbers>
#include <sstream>

#include "compiler/calibration/calibration.hpp"
#include "compiler/camera/tone_curve.hpp"
#include "compiler/outline/outlines_mm.hpp"
#include "compiler/outline/rings_csv.hpp"
#include "geometry/ring_ops.hpp"
#include "synthetic_photo.hpp"

namespace scara::compiler {
namespace {

using testing::SyntheticScene;
const std::string kSamples = SCARA_SAMPLES_DIR;

SyntheticScene scene_of(std::vector<geometry::ShapeMm> shapes, double blur = 0.8, double noise = 2) {
  SyntheticScene s;
  s.shapes_mm = std::move(shapes);
  s.mm_to_px = testing::reference_mm_to_px();
  s.blur_sigma_px = blur;
  s.noise_sigma = noise;
  return s;
}

ContourResult run(const SyntheticScene& scene, VisionOptions o = {}) {
  auto r = extract_outlines(testing::render(scene), testing::truth_calibration(scene), std::nullopt, o);
  EXPECT_TRUE(r) << (r ? "" : r.error().message);
  return r ? *r : ContourResult{};
}

void expect_valid_topology(const std::vector<geometry::ShapeMm>& shapes) {
  for (std::size_t s = 0; s < shapes.size(); ++s) {
    EXPECT_TRUE(geometry::is_oriented(shapes[s])) << "shape " << s;
    EXPECT_FALSE(geometry::find_self_intersection(shapes[s].outer)) << "shape " << s;
    for (const auto& hole : shapes[s].holes) {
      EXPECT_FALSE(geometry::find_self_intersection(hole));
      EXPECT_TRUE(geometry::rings_disjoint(shapes[s].outer, hole));
      EXPECT_TRUE(geometry::contains(shapes[s].outer, hole.points.front()));
    }
    for (std::size_t t = 0; t < s; ++t) EXPECT_TRUE(geometry::rings_disjoint(shapes[s].outer, shapes[t].outer));
  }
}

TEST(Outlines, OuterCcwHolesCwThroughEveryMapping) {
  // The paper's axis swap reverses orientation; the homography keeps it. Both must come out right.
  SyntheticScene scene = scene_of(testing::several_objects_mm());
  const auto r = run(scene);
  ASSERT_EQ(r.shapes_mm.size(), 4u);
  EXPECT_EQ(r.report.holes_found, 3);
  expect_valid_topology(r.shapes_mm);
  Calibration mirrored = testing::truth_calibration(scene);
  for (int i = 3; i < 6; ++i) mirrored.px_to_mm[static_cast<std::size_t>(i)] *= -1;  // y_mm -> -y_mm
  auto m = extract_outlines(testing::render(scene), mirrored, std::nullopt, VisionOptions{});
  ASSERT_TRUE(m);
  expect_valid_topology(m->shapes_mm);
}

// Sub-pixel bias: the mean edge offset is Δarea / perimeter. The raw pixel-centre trace
// lies about half a pixel (0.28 mm) inside; the refined edge must be within 0.025 mm (a
// straight edge measures ~0.006 mm; a 20 mm disc keeps ~-0.018 mm of curvature bias).
// (Simplification is off here: its chords lie inside convex curves, by up to 2/3 of its
// tolerance on average; that is the simplifier's documented error, not the edge's.)
TEST(Outlines, HalfPixelBiasIsGone) {
  const std::vector<geometry::ShapeMm> disc{{testing::regular_polygon(60, 165, 20, 256), {}}};
  const std::vector<geometry::ShapeMm> square{{testing::rectangle(40, 140, 80, 180), {}}};
  for (const auto& truth : {disc, square}) {
    const SyntheticScene scene = scene_of(truth);
    const double true_area = geometry::area_mm2(truth[0]);
    const double perimeter = geometry::perimeter_mm(truth[0].outer);
    VisionOptions raw;
    raw.refine_edges = false;
    raw.simplify_tolerance_mm = 0;
    VisionOptions refined;
    refined.simplify_tolerance_mm = 0;
    const double raw_offset = (geometry::area_mm2(run(scene, raw).shapes_mm[0]) - true_area) / perimeter;
    const double offset = (geometry::area_mm2(run(scene, refined).shapes_mm[0]) - true_area) / perimeter;
    EXPECT_LT(raw_offset, -0.2);
    EXPECT_NEAR(offset, 0.0, 0.025);
  }
}

TEST(Outlines, SquareEdgesSitOnTheTruth) {
  const std::vector<geometry::ShapeMm> square{{testing::rectangle(40, 140, 80, 180), {}}};
  const auto r = run(scene_of(square));
  const auto to = geometry::boundary_distance(square, r.shapes_mm, 0.05);
  const auto from = geometry::boundary_distance(r.shapes_mm, square, 0.05);
  EXPECT_LT(to.rms_mm, 0.05);
  EXPECT_LT(to.max_mm, 0.15);
  EXPECT_LT(from.max_mm, 0.15);
  VisionOptions unsimplified;
  unsimplified.simplify_tolerance_mm = 0;
  const auto raw = run(scene_of(square), unsimplified);
  EXPECT_LT(r.shapes_mm[0].outer.points.size() * 4, raw.shapes_mm[0].outer.points.size());
}

// Corners are rebuilt only where the optics rounded a sharp corner: a part with 5 mm
// (8.8 px) fillets must keep them.
TEST(Outlines, FilletsStayRound) {
  geometry::ShapeMm rounded;
  const double r = 5, x0 = 40, y0 = 140, x1 = 80, y1 = 180;
  const double cx[4] = {x1 - r, x1 - r, x0 + r, x0 + r}, cy[4] = {y0 + r, y1 - r, y1 - r, y0 + r};
  for (int c = 0; c < 4; ++c)
    for (int i = 0; i <= 16; ++i) {
      const double a = (c - 1) * std::numbers::pi / 2 + i * std::numbers::pi / 32;
      rounded.outer.points.push_back({cx[c] + r * std::cos(a), cy[c] + r * std::sin(a)});
    }
  const std::vector<geometry::ShapeMm> truth{rounded};
  const auto result = run(scene_of(truth));
  const auto to = geometry::boundary_distance(truth, result.shapes_mm, 0.05);
  const auto from = geometry::boundary_distance(result.shapes_mm, truth, 0.05);
  EXPECT_LT(to.max_mm, 0.2);
  EXPECT_LT(from.max_mm, 0.2);  // a rebuilt sharp corner would sit r(√2-1) = 2.07 mm out
}

TEST(Outlines, HarrisModeGivesThePolygon) {
  const SyntheticScene scene = scene_of(testing::part_with_hole_mm());
  VisionOptions o;
  o.outline = OutlineMode::kHarris;
  const auto r = run(scene, o);
  ASSERT_EQ(r.shapes_mm.size(), 1u);
  EXPECT_EQ(r.shapes_mm[0].outer.points.size(), 7u);
  ASSERT_EQ(r.shapes_mm[0].holes.size(), 1u);
  EXPECT_EQ(r.shapes_mm[0].holes[0].points.size(), 4u);
  const auto to = geometry::boundary_distance(scene.shapes_mm, r.shapes_mm, 0.05);
  EXPECT_LT(to.max_mm, 0.35);
  expect_valid_topology(r.shapes_mm);
}

TEST(Outlines, HarrisModeReportsRingsWithoutCorners) {
  const SyntheticScene scene = scene_of({{testing::regular_polygon(60, 165, 20, 256), {}}});
  VisionOptions o;
  o.outline = OutlineMode::kHarris;
  const auto r = run(scene, o);
  ASSERT_EQ(r.shapes_mm.size(), 1u);
  bool reported = false;
  for (const auto& note : r.report.notes) reported |= note.find("not Harris polygons") != std::string::npos;
  EXPECT_TRUE(reported);
}

TEST(Outlines, LensDistortionIsRemovedWithTheCameraModel) {
  CameraModel lens;
  lens.image_width_px = 1280;
  lens.image_height_px = 720;
  lens.fx_px = lens.fy_px = 1000;
  lens.cx_px = 640;
  lens.cy_px = 360;
  lens.distortion = {-0.25, 0.05, 0.001, -0.0005, 0};
  SyntheticScene scene = scene_of(testing::part_with_hole_mm());
  scene.lens = lens;
  const cv::Mat photo = testing::render(scene);
  const Calibration calibration = testing::truth_calibration(scene);  // maps undistorted px
  auto with = extract_outlines(photo, calibration, lens, VisionOptions{});
  ASSERT_TRUE(with) << with.error().message;
  const auto to = geometry::boundary_distance(scene.shapes_mm, with->shapes_mm, 0.05);
  const auto from = geometry::boundary_distance(with->shapes_mm, scene.shapes_mm, 0.05);
  EXPECT_LT(to.rms_mm, 0.1);
  EXPECT_LT(to.max_mm, 0.35);
  EXPECT_LT(from.max_mm, 0.35);
  auto without = extract_outlines(photo, calibration, std::nullopt, VisionOptions{});
  ASSERT_TRUE(without);
  EXPECT_GT(geometry::boundary_distance(scene.shapes_mm, without->shapes_mm, 0.05).max_mm, 1.0);
}

std::vector<geometry::ShapeMm> read_truth(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "ring,role,x_mm,y_mm");
  std::vector<geometry::ShapeMm> shapes;
  int current = -1;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    std::string ring, role, x, y;
    std::getline(row, ring, ',');
    std::getline(row, role, ',');
    std::getline(row, x, ',');
    std::getline(row, y, ',');
    if (std::stoi(ring) != current) {
      current = std::stoi(ring);
      if (role == "outer") shapes.emplace_back();
      else shapes.back().holes.emplace_back();
    }
    geometry::RingMm& r = role == "outer" ? shapes.back().outer : shapes.back().holes.back();
    r.points.push_back({std::stod(x), std::stod(y)});
  }
  return shapes;
}

class SamplePhotos : public ::testing::TestWithParam<const char*> {};

TEST_P(SamplePhotos, MeetTheAccuracyGoal) {
  const std::string name = GetParam();
  const cv::Mat photo = cv::imread(kSamples + "/photos/" + name + ".jpg", cv::IMREAD_COLOR);
  ASSERT_FALSE(photo.empty());
  EXPECT_EQ(photo.cols, 1280);
  EXPECT_EQ(photo.rows, 720);
  auto calibration = load_calibration(kSamples + "/calib/reference-camera.yaml");
  ASSERT_TRUE(calibration) << calibration.error();
  const auto truth = read_truth(kSamples + "/photos/" + name + ".truth.csv");
  // The sample photos are encoded as a webcam's (sRGB): read as scara-cc reads them by default.
  const cv::Mat linear = linear_photo(photo, ToneCurve{});
  for (const char* mode : {"paper", "auto"}) {
    auto r = extract_outlines(linear, *calibration, std::nullopt, *parse_threshold(mode, VisionOptions{}));
    ASSERT_TRUE(r) << r.error().message;
    ASSERT_EQ(r->shapes_mm.size(), truth.size()) << mode;
    const auto to = geometry::boundary_distance(truth, r->shapes_mm, 0.05);
    const auto from = geometry::boundary_distance(r->shapes_mm, truth, 0.05);
    EXPECT_LE(to.rms_mm, 0.1) << mode;
    EXPECT_LE(to.max_mm, 0.35) << mode;
    EXPECT_LE(from.rms_mm, 0.1) << mode;
    EXPECT_LE(from.max_mm, 0.35) << mode;
    expect_valid_topology(r->shapes_mm);
  }
}

INSTANTIATE_TEST_SUITE_P(Synthetic, SamplePhotos, ::testing::Values("part-with-hole", "several-objects"));

TEST(RealPhoto, PcaTest1HasSixParts) {
  const cv::Mat photo = cv::imread(kSamples + "/photos/pca_test1.jpg", cv::IMREAD_COLOR);
  ASSERT_FALSE(photo.empty());
  auto calibration = load_calibration(kSamples + "/calib/pca_test1.yaml");
  ASSERT_TRUE(calibration);
  auto r = extract_outlines(photo, *calibration, std::nullopt, *parse_threshold("auto", VisionOptions{}));
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->shapes_mm.size(), 6u);
  EXPECT_EQ(r->report.skipped_at_border, 1);  // the dark surround of the panel
  expect_valid_topology(r->shapes_mm);
  for (const auto& s : r->shapes_mm) {
    for (const auto& p : s.outer.points) {
      EXPECT_GE(p.x_mm, 0);
      EXPECT_LE(p.x_mm, 150);
      EXPECT_GE(p.y_mm, 110);
      EXPECT_LE(p.y_mm, 220);
    }
  }
}

TEST(RingsCsv, FormatIsFixed) {
  const std::vector<geometry::ShapeMm> shapes{
      {{{{0, 0}, {10, 0}, {10, -0.00001}}}, {{{{1, 1}, {2, 1.5}, {1.25, 2}}}}}, {{{{20, 0}, {30, 0}, {25, 5}}}, {}}};
  EXPECT_EQ(rings_csv(shapes),
            "ring,role,x_mm,y_mm\n"
            "0,outer,0.0000,0.0000\n0,outer,10.0000,0.0000\n0,outer,10.0000,0.0000\n"
            "1,hole,1.0000,1.0000\n1,hole,2.0000,1.5000\n1,hole,1.2500,2.0000\n"
            "2,outer,20.0000,0.0000\n2,outer,30.0000,0.0000\n2,outer,25.0000,5.0000\n");
}

TEST(RingsCsv, SamePhotoSameBytes) {
  const SyntheticScene scene = scene_of(testing::several_objects_mm());
  EXPECT_EQ(rings_csv(run(scene).shapes_mm), rings_csv(run(scene).shapes_mm));
}

}  // namespace
}  // namespace scara::compiler
