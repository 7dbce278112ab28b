// Threshold modes, clean-up and bad inputs of the vision stage on synthetic photos.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <numbers>

#include "compiler/outline/outlines_mm.hpp"
#include "geometry/ring_ops.hpp"
#include "synthetic_photo.hpp"

namespace scara::compiler {
namespace {

using testing::SyntheticScene;

SyntheticScene scene_of(std::vector<geometry::ShapeMm> shapes) {
  SyntheticScene s;
  s.shapes_mm = std::move(shapes);
  s.mm_to_px = testing::reference_mm_to_px();
  s.blur_sigma_px = 0.8;
  s.noise_sigma = 2;
  return s;
}

VisionOptions threshold(const char* text) {
  auto o = parse_threshold(text, VisionOptions{});
  EXPECT_TRUE(o) << o.error();
  return *o;
}

double total_area(const std::vector<geometry::ShapeMm>& shapes) {
  double a = 0;
  for (const auto& s : shapes) a += geometry::area_mm2(s);
  return a;
}

class ThresholdModes : public ::testing::TestWithParam<const char*> {};

TEST_P(ThresholdModes, FindThePartAndItsHole) {
  SyntheticScene scene = scene_of(testing::part_with_hole_mm());
  scene.colour = true;
  auto r = extract_outlines(testing::render(scene), testing::truth_calibration(scene), std::nullopt, threshold(GetParam()));
  ASSERT_TRUE(r) << r.error().message;
  ASSERT_EQ(r->shapes_mm.size(), 1u);
  EXPECT_EQ(r->shapes_mm[0].holes.size(), 1u);
  EXPECT_NEAR(total_area(r->shapes_mm), total_area(scene.shapes_mm), 0.005 * total_area(scene.shapes_mm));
}

INSTANTIATE_TEST_SUITE_P(Modes, ThresholdModes, ::testing::Values("paper", "otsu", "auto", "grey:110"));

// A 6 mm disc (10.6 px radius): the refined edge keeps a small curvature bias (about
// -0.04 mm, see outlines_test), so its area is within 2 %.
TEST(Masks, AdaptiveFindsSmallParts) {
  SyntheticScene scene = scene_of({{testing::regular_polygon(60, 160, 6, 48), {}}});
  auto r = extract_outlines(testing::render(scene), testing::truth_calibration(scene), std::nullopt,
                            threshold("adaptive:51,10"));
  ASSERT_TRUE(r) << r.error().message;
  ASSERT_EQ(r->shapes_mm.size(), 1u);
  EXPECT_NEAR(total_area(r->shapes_mm), total_area(scene.shapes_mm), 0.02 * total_area(scene.shapes_mm));
}

TEST(Masks, AutoCopesWithUnevenLightingWhereTheFixedRangeFails) {
  SyntheticScene scene = scene_of(testing::several_objects_mm());
  scene.object_level = 45;  // a grey part: above the paper's luminance range
  scene.lighting_falloff = 0.6;
  const cv::Mat photo = testing::render(scene);
  auto fixed = extract_outlines(photo, testing::truth_calibration(scene), std::nullopt, threshold("paper"));
  if (fixed) {
    EXPECT_GT(std::abs(total_area(fixed->shapes_mm) - total_area(scene.shapes_mm)), 0.05 * total_area(scene.shapes_mm));
  }
  auto r = extract_outlines(photo, testing::truth_calibration(scene), std::nullopt, threshold("auto"));
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->shapes_mm.size(), 4u);
  EXPECT_NEAR(total_area(r->shapes_mm), total_area(scene.shapes_mm), 0.01 * total_area(scene.shapes_mm));
}

TEST(Masks, GreyAndColourPhotosGiveTheSameOutlines) {
  SyntheticScene scene = scene_of(testing::part_with_hole_mm());
  scene.noise_sigma = 0;
  const cv::Mat grey = testing::render(scene);
  cv::Mat colour;
  cv::cvtColor(grey, colour, cv::COLOR_GRAY2BGR);
  auto a = extract_outlines(grey, testing::truth_calibration(scene), std::nullopt, VisionOptions{});
  auto b = extract_outlines(colour, testing::truth_calibration(scene), std::nullopt, VisionOptions{});
  ASSERT_TRUE(a);
  ASSERT_TRUE(b);
  EXPECT_NEAR(total_area(a->shapes_mm), total_area(b->shapes_mm), 1e-9);
}

TEST(Masks, LightPartsOnDarkGround) {
  SyntheticScene scene = scene_of(testing::part_with_hole_mm());
  scene.ground_level = 30;
  scene.object_level = 210;
  auto r = extract_outlines(testing::render(scene), testing::truth_calibration(scene), std::nullopt,
                            threshold("otsu,light"));
  ASSERT_TRUE(r) << r.error().message;
  ASSERT_EQ(r->shapes_mm.size(), 1u);
  EXPECT_NEAR(total_area(r->shapes_mm), total_area(scene.shapes_mm), 0.005 * total_area(scene.shapes_mm));
}

TEST(Masks, EqualizeStillFindsThePart) {
  SyntheticScene scene = scene_of(testing::part_with_hole_mm());
  VisionOptions o = threshold("otsu");
  o.equalize = true;
  auto r = extract_outlines(testing::render(scene), testing::truth_calibration(scene), std::nullopt, o);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->shapes_mm.size(), 1u);
}

TEST(CleanUp, FillHolesRemovesThem) {
  SyntheticScene scene = scene_of(testing::part_with_hole_mm());
  VisionOptions o;
  o.fill_holes = true;
  auto r = extract_outlines(testing::render(scene), testing::truth_calibration(scene), std::nullopt, o);
  ASSERT_TRUE(r);
  EXPECT_TRUE(r->shapes_mm[0].holes.empty());
  EXPECT_EQ(r->report.holes_found, 0);
}

TEST(CleanUp, SmallObjectsAndHolesAreRemovedAndCounted) {
  geometry::ShapeMm part = testing::part_with_hole_mm()[0];
  part.holes.push_back(testing::reversed(testing::rectangle(85, 140, 86.5, 141.5)));  // 2.25 mm² hole
  SyntheticScene scene = scene_of({part, {testing::rectangle(108, 200, 112, 204), {}}});  // 16 mm² speck
  VisionOptions o;
  o.min_hole_area_mm2 = 5;
  auto r = extract_outlines(testing::render(scene), testing::truth_calibration(scene), std::nullopt, o);
  ASSERT_TRUE(r) << r.error().message;
  ASSERT_EQ(r->shapes_mm.size(), 1u);
  EXPECT_EQ(r->report.removed_small, 1);
  EXPECT_EQ(r->report.holes_filled_small, 1);
  EXPECT_EQ(r->shapes_mm[0].holes.size(), 1u);

  VisionOptions strict;
  strict.min_area_mm2 = 1e6;
  auto none = extract_outlines(testing::render(scene), testing::truth_calibration(scene), std::nullopt, strict);
  ASSERT_FALSE(none);
  EXPECT_EQ(none.error().kind, VisionFailure::Kind::kNoObject);
  EXPECT_NE(none.error().message.find("no object above the minimum area 1000000.0 mm²"), std::string::npos);
}

TEST(Border, ObjectsTouchingTheBorderAreReportedAndSkippedOnesNotRefined) {
  // The reference camera sees x_mm up to ~127: a plate from 110 to 140 mm runs off the image.
  SyntheticScene scene = scene_of({testing::part_with_hole_mm()[0], {testing::rectangle(110, 130, 140, 150), {}}});
  const cv::Mat photo = testing::render(scene);
  const auto calibration = testing::truth_calibration(scene);
  auto skip = extract_outlines(photo, calibration, std::nullopt, VisionOptions{});
  ASSERT_TRUE(skip);
  EXPECT_EQ(skip->shapes_mm.size(), 1u);
  EXPECT_EQ(skip->report.skipped_at_border, 1);
  ASSERT_FALSE(skip->report.checks.empty());
  EXPECT_NE(skip->report.checks[0].find("touches the image border"), std::string::npos);

  VisionOptions fail;
  fail.border = BorderPolicy::kFail;
  auto failed = extract_outlines(photo, calibration, std::nullopt, fail);
  ASSERT_FALSE(failed);
  EXPECT_EQ(failed.error().kind, VisionFailure::Kind::kBorderObject);
  EXPECT_GE(failed.error().object, 1);
  EXPECT_NE(failed.error().message.find("object " + std::to_string(failed.error().object) + " ("), std::string::npos);

  VisionOptions keep;
  keep.border = BorderPolicy::kKeep;
  auto kept = extract_outlines(photo, calibration, std::nullopt, keep);
  ASSERT_TRUE(kept);
  EXPECT_EQ(kept->shapes_mm.size(), 2u);
  // A skipped object is not refined (its corners are not fitted): only a kept one is.
  EXPECT_GT(kept->report.fit_evaluations, skip->report.fit_evaluations);
  EXPECT_GT(skip->report.fit_evaluations, 0);

  SyntheticScene only_border = scene_of({{testing::rectangle(110, 130, 140, 150), {}}});
  auto nothing = extract_outlines(testing::render(only_border), calibration, std::nullopt, VisionOptions{});
  ASSERT_FALSE(nothing);
  EXPECT_NE(nothing.error().message.find("away from the image border"), std::string::npos);
}

TEST(BadInput, EmptyWhiteBlackAndWrongImages) {
  const Calibration c = testing::truth_calibration(scene_of({}));
  auto empty = extract_outlines(cv::Mat(), c, std::nullopt, VisionOptions{});
  ASSERT_FALSE(empty);
  EXPECT_EQ(empty.error().kind, VisionFailure::Kind::kBadImage);
  auto white = extract_outlines(cv::Mat(720, 1280, CV_8UC3, cv::Scalar::all(230)), c, std::nullopt, VisionOptions{});
  ASSERT_FALSE(white);
  EXPECT_EQ(white.error().kind, VisionFailure::Kind::kEmptyMask);
  auto black = extract_outlines(cv::Mat(720, 1280, CV_8UC3, cv::Scalar::all(0)), c, std::nullopt, VisionOptions{});
  ASSERT_FALSE(black);
  EXPECT_EQ(black.error().kind, VisionFailure::Kind::kFullMask);
  EXPECT_NE(black.error().message.find("all dark"), std::string::npos);
  auto floats = extract_outlines(cv::Mat(720, 1280, CV_32F, cv::Scalar::all(0.5)), c, std::nullopt, VisionOptions{});
  ASSERT_FALSE(floats);
  EXPECT_EQ(floats.error().kind, VisionFailure::Kind::kBadImage);
  VisionOptions bad;
  bad.luminance = {40, 20};
  auto options = extract_outlines(cv::Mat(720, 1280, CV_8UC1, cv::Scalar::all(200)), c, std::nullopt, bad);
  ASSERT_FALSE(options);
  EXPECT_EQ(options.error().kind, VisionFailure::Kind::kBadOptions);
}

TEST(BadInput, CameraModelOfAnotherSize) {
  SyntheticScene scene = scene_of(testing::part_with_hole_mm());
  CameraModel camera;
  camera.image_width_px = 640;
  camera.image_height_px = 480;
  camera.fx_px = camera.fy_px = 500;
  auto r = extract_outlines(testing::render(scene), testing::truth_calibration(scene), camera, VisionOptions{});
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("calibrated at 640x480"), std::string::npos);
}

}  // namespace
}  // namespace scara::compiler
