// Features the photo shows that the outline does not follow are reported (outline_vs_photo.cpp):
// a 2 px spike bent off the pixel grid, which the mask loses at blur 1 and more; and no report
// where the outline follows the photo (the bench's classes, the sample scenes, real photos); a
// straight spike the mask lost, reported alike wherever it lies, across the compared area's edge too.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "compiler/calibration/calibration.hpp"
#include "compiler/vision/checks/outline_vs_photo.hpp"
#include "compiler/outline/outlines_mm.hpp"
#include "geometry/ring_ops.hpp"
#include "class_photo.hpp"
#include "shape_classes.hpp"
#include "synthetic_photo.hpp"

namespace scara::compiler {
namespace {

const std::string kSamples = SCARA_SAMPLES_DIR;
constexpr double kPx = 0.565;  // mm per px

std::string notes_of(const ContourResult& r) {
  std::string all;
  for (const auto& check : r.report.checks) all += check + "\n";
  return all;
}

bool reports_a_missed_feature(const ContourResult& r) {
  return notes_of(r).find("not followed by the outline") != std::string::npos;
}

bool reports_a_cut(const ContourResult& r) { return notes_of(r).find("cut from the outline") != std::string::npos; }

// A plate (the classes' 60 x 24 mm) with one spike 2 px wide standing on its bottom edge:
// 6 mm straight out, then bent by 45° for another 6 mm (CCW).
geometry::RingMm plate_with_bent_spike() {
  const double cx = 62, cy = 165, x0 = cx - 30, x1 = cx + 30, y0 = cy - 12, y1 = cy + 12;
  const double h = kPx;  // half the width
  const double base = cx - 5;
  const geometry::PointMm c1{base, y0 - 6};
  const double u = 1 / std::sqrt(2.0);
  const geometry::PointMm c2{c1.x_mm + 6 * u, c1.y_mm - 6 * u};
  // Sides offset by h from the centre line (0,-1) then (u,-u); mitred at the bend.
  const double n0x = -1, n0y = 0, n1x = -u, n1y = -u;  // right-hand normals of the two legs
  const double mx = (n0x + n1x) / (1 + n0x * n1x + n0y * n1y), my = (n0y + n1y) / (1 + n0x * n1x + n0y * n1y);
  geometry::RingMm ring;
  ring.points = {{x0, y0},
                 {base - h, y0},
                 {c1.x_mm + h * mx, c1.y_mm + h * my},
                 {c2.x_mm + h * n1x, c2.y_mm + h * n1y},
                 {c2.x_mm - h * n1x, c2.y_mm - h * n1y},
                 {c1.x_mm - h * mx, c1.y_mm - h * my},
                 {base + h, y0},
                 {x1, y0},
                 {x1, y1},
                 {x0, y1}};
  return ring;
}

// The bent spike is kept (the outline within 0.3 mm of it both ways) or reported, never
// silently lost, at the blurs where the mask loses its diagonal leg.
TEST(MissedFeatures, BentSpikeIsKeptOrReported) {
  for (const double blur : {1.0, 1.2})
    for (int seed = 1; seed <= 10; ++seed) {
      const testing::Imaging imaging{"bent spike", blur, 3, 0.25, 85, 6, false};
      const auto r = testing_kit::run({{plate_with_bent_spike(), {}}}, imaging, seed);
      const double to = geometry::boundary_distance(r.truth, r.result.shapes_mm, 0.05).max_mm;
      const double ot = geometry::boundary_distance(r.result.shapes_mm, r.truth, 0.05).max_mm;
      const bool kept = to <= 0.3 && ot <= 0.3;
      EXPECT_TRUE(kept || reports_a_missed_feature(r.result) || reports_a_cut(r.result))
          << "blur " << blur << " seed " << seed << ": t->o " << to << " mm, o->t " << ot << " mm\n"
          << notes_of(r.result);
    }
}

// No report where the outline follows the photo: every class of the bench at its three
// conditions, at one seed the bench's default sweep leaves out (vision_accuracy_bench counts
// the reports over its seeds: `vision_accuracy_bench 23`).
TEST(MissedFeatures, NoReportOnTheBenchClasses) {
  for (const testing::Imaging* imaging : {&testing::kMildImaging, &testing::kTiltedLensImaging, &testing::kHardImaging})
    for (const int seed : {22})
      for (const auto& c : testing::shape_classes(0.37 * seed)) {
        const auto r = testing_kit::run(c.shapes, *imaging, seed);
        EXPECT_FALSE(reports_a_missed_feature(r.result))
            << c.name << ", " << imaging->name << ", seed " << seed << ":\n" << notes_of(r.result);
      }
}

ContourResult outlines_of(const std::string& photo_file, const std::string& calibration_file) {
  const cv::Mat photo = cv::imread(kSamples + "/photos/" + photo_file, cv::IMREAD_COLOR);
  EXPECT_FALSE(photo.empty()) << photo_file;
  auto calibration = load_calibration(kSamples + "/calib/" + calibration_file);
  EXPECT_TRUE(calibration);
  if (photo.empty() || !calibration) return {};
  auto found = extract_outlines(photo, *calibration, std::nullopt, VisionOptions{});
  EXPECT_TRUE(found) << photo_file << ": " << (found ? "" : found.error().message);
  return found ? *found : ContourResult{};
}

// Nor on the sample scenes and the real photos (the sweets' highlights, the table's grain and
// vignetting, the parts' shadows).
TEST(MissedFeatures, NoReportOnSampleAndRealPhotos) {
  for (const auto& [photo, calibration] : std::vector<std::pair<std::string, std::string>>{
           {"part-with-hole.jpg", "reference-camera.yaml"},
           {"several-objects.jpg", "reference-camera.yaml"},
           {"pca_test1.jpg", "pca_test1.yaml"},
           {"stuff.jpg", "pca_test1.yaml"},
           {"smarties.png", "pca_test1.yaml"}}) {
    const ContourResult r = outlines_of(photo, calibration);
    EXPECT_FALSE(reports_a_missed_feature(r)) << photo << ":\n" << notes_of(r);
  }
}

// A dark plate 120 x 60 px on a light ground, its edges a quarter pixel off the pixel grid and
// blurred to σ 0.8 px, with a straight spike 2 px wide standing on its top edge that the mask
// and the outline lack. The spike's region of the difference fills its own box (its width is
// read next to the box) and, past 16 px, runs out of the compared area (the box and 16 px).
struct SpikeScene {
  cv::Mat grey, mask;
  cv::Rect box;
  std::vector<std::vector<PointPx>> rings_px;
};

SpikeScene spike_scene(cv::Point offset, int spike_px) {
  constexpr int kFine = 8;  // drawn at 8x, then averaged over each pixel
  const auto fine = [](double coarse) { return static_cast<int>(std::lround((coarse + 0.5) * kFine)); };
  SpikeScene s;
  const double x0 = 59.75 + offset.x, y0 = 79.75 + offset.y, x1 = x0 + 120, y1 = y0 + 60, spike_x = x0 + 40;
  cv::Mat drawn(260 * kFine, 340 * kFine, CV_8U, cv::Scalar(200));
  cv::rectangle(drawn, cv::Point(fine(x0), fine(y0)), cv::Point(fine(x1) - 1, fine(y1) - 1), cv::Scalar(50), cv::FILLED);
  cv::rectangle(drawn, cv::Point(fine(spike_x), fine(y0 - spike_px)), cv::Point(fine(spike_x + 2) - 1, fine(y0) - 1),
                cv::Scalar(50), cv::FILLED);
  cv::Mat photo;
  cv::resize(drawn, photo, cv::Size(340, 260), 0, 0, cv::INTER_AREA);
  cv::GaussianBlur(photo, s.grey, cv::Size(), std::sqrt(0.8 * 0.8 - 1.0 / 12));
  s.box = cv::Rect(60 + offset.x, 80 + offset.y, 120, 60);  // the pixels whose centres the plate holds
  s.mask = cv::Mat::zeros(photo.size(), CV_8U);
  cv::rectangle(s.mask, s.box, cv::Scalar(255), cv::FILLED);
  s.rings_px = {{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}};
  return s;
}

std::vector<vision::MissedFeature> missed_in(const SpikeScene& s) {
  return vision::missed_features(s.grey, s.mask, (s.box.tl() + s.box.br()) / 2, s.box, s.rings_px, 0.8);
}

TEST(MissedFeatures, AStraightSpikeIsReportedTheSameWhereverItLies) {
  for (const int spike_px : {10, 30}) {
    const auto here = missed_in(spike_scene({0, 0}, spike_px));
    ASSERT_EQ(here.size(), 1u) << "spike " << spike_px << " px";
    const vision::MissedFeature& f = here[0];
    EXPECT_TRUE(f.object_side);
    EXPECT_GE(f.where_px.x_px, 99);
    EXPECT_LE(f.where_px.x_px, 102);
    EXPECT_LT(f.where_px.y_px, 80);
    EXPECT_GE(f.where_px.y_px, 80 - std::min(spike_px, 16));
    EXPECT_GE(f.area_px2, 2.0 * std::min(spike_px, 16) * 0.5);
    const cv::Point shift(37, 23);
    const auto there = missed_in(spike_scene(shift, spike_px));
    ASSERT_EQ(there.size(), 1u) << "spike " << spike_px << " px, shifted";
    EXPECT_EQ(there[0].where_px.x_px, f.where_px.x_px + shift.x);
    EXPECT_EQ(there[0].where_px.y_px, f.where_px.y_px + shift.y);
    EXPECT_EQ(there[0].area_px2, f.area_px2);
    EXPECT_EQ(there[0].object_side, f.object_side);
  }
}

}  // namespace
}  // namespace scara::compiler
