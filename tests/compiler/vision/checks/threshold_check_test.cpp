// The default threshold on real photos, and the warnings of a threshold mode that fails.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <string>

#include "compiler/calibration/calibration.hpp"
#include "compiler/outline/outlines_mm.hpp"
#include "geometry/ring_ops.hpp"
#include "synthetic_photo.hpp"

namespace scara::compiler {
namespace {

const std::string kSamples = SCARA_SAMPLES_DIR;

VisionOptions threshold(const char* text) { return *parse_threshold(text, VisionOptions{}); }

bool has_note(const ContourResult& r, const std::string& text) {
  for (const auto& note : r.report.checks)
    if (note.find(text) != std::string::npos) return true;
  return false;
}

std::string notes_of(const ContourResult& r) {
  std::string all;
  for (const auto& note : r.report.checks) all += note + "\n";
  return all;
}

testing::SyntheticScene scene_of(std::vector<geometry::ShapeMm> shapes) {
  testing::SyntheticScene s;
  s.shapes_mm = std::move(shapes);
  s.mm_to_px = testing::reference_mm_to_px();
  s.blur_sigma_px = 0.8;
  s.noise_sigma = 2;
  return s;
}

TEST(Defaults, TheDefaultThresholdIsAuto) { EXPECT_EQ(VisionOptions{}.threshold, ThresholdMode::kAuto); }

// A small part on a textured table with a gentle light gradient: Otsu splits the ground itself.
TEST(ThresholdWarnings, OtsuOnASmallPartSaysTheMaskIsBackground) {
  testing::SyntheticScene scene = scene_of({{testing::rectangle(55, 160, 63, 168), {}}});
  scene.lighting_falloff = 0.2;
  cv::Mat photo = testing::render(scene);
  cv::Mat texture(photo.size(), CV_32F);
  cv::RNG rng(7);
  rng.fill(texture, cv::RNG::NORMAL, 0.0, 60.0);
  cv::GaussianBlur(texture, texture, cv::Size(0, 0), 8);  // blotches of ±10 grey levels, ~20 px
  cv::Mat textured;
  photo.convertTo(textured, CV_32F);
  textured += texture;
  textured.convertTo(photo, CV_8U);
  auto otsu = extract_outlines(photo, testing::truth_calibration(scene), std::nullopt, threshold("otsu"));
  ASSERT_TRUE(otsu) << otsu.error().message;
  EXPECT_GT(otsu->shapes_mm.size(), 1u);
  EXPECT_TRUE(has_note(*otsu, "threshold otsu: ")) << notes_of(*otsu);
  EXPECT_TRUE(has_note(*otsu, "the mask follows background texture or lighting, not parts; try --threshold auto"))
      << notes_of(*otsu);
  auto fine = extract_outlines(photo, testing::truth_calibration(scene), std::nullopt, VisionOptions{});
  ASSERT_TRUE(fine) << fine.error().message;
  EXPECT_EQ(fine->shapes_mm.size(), 1u);
  EXPECT_FALSE(has_note(*fine, "threshold auto")) << notes_of(*fine);
}

// Half the parts are grey (L above the paper's 29): the paper's ranges see only the others, and say so.
TEST(ThresholdWarnings, PaperNamesTheModeThatFindsTheMissedParts) {
  testing::SyntheticScene scene = scene_of(testing::several_objects_mm());
  scene.object_level = 10;
  const cv::Mat dark = testing::render(scene);
  scene.object_level = 70;
  cv::Mat photo = testing::render(scene);
  dark.colRange(0, photo.cols / 2).copyTo(photo.colRange(0, photo.cols / 2));  // dark parts on the left only
  auto paper = extract_outlines(photo, testing::truth_calibration(scene), std::nullopt, threshold("paper"));
  ASSERT_TRUE(paper) << paper.error().message;
  auto all = extract_outlines(photo, testing::truth_calibration(scene), std::nullopt, VisionOptions{});
  ASSERT_TRUE(all) << all.error().message;
  EXPECT_EQ(all->shapes_mm.size(), 4u);
  ASSERT_LT(paper->shapes_mm.size(), all->shapes_mm.size());
  EXPECT_TRUE(has_note(*paper, "threshold hls/paper misses")) << notes_of(*paper);
  EXPECT_TRUE(has_note(*paper, "use --threshold auto")) << notes_of(*paper);
  EXPECT_FALSE(has_note(*all, "misses")) << notes_of(*all);
}

// A real photo no one here made (Debian's opencv-doc, see samples/photos/README.md): small
// objects on a vignetted wooden table. The default finds the dark ones; the paper's fixed
// ranges find nothing and say which mode to try.
TEST(RealPhoto, StuffOnAWoodenTable) {
  const cv::Mat photo = cv::imread(kSamples + "/photos/stuff.jpg", cv::IMREAD_COLOR);
  ASSERT_FALSE(photo.empty());
  auto calibration = load_calibration(kSamples + "/calib/pca_test1.yaml");
  ASSERT_TRUE(calibration);
  auto found = extract_outlines(photo, *calibration, std::nullopt, VisionOptions{});
  ASSERT_TRUE(found) << found.error().message;
  // The black cap and the pencil at least (the pencil is the longest: over 60 mm at 0.23 mm/px).
  EXPECT_GE(found->shapes_mm.size(), 2u);
  auto paper = extract_outlines(photo, *calibration, std::nullopt, threshold("paper"));
  ASSERT_FALSE(paper);
  EXPECT_EQ(paper.error().kind, VisionFailure::Kind::kEmptyMask);
  EXPECT_NE(paper.error().message.find("--threshold auto"), std::string::npos);
}

// A real photo (opencv-doc's smarties.png, samples/photos): fifteen sugar-coated sweets, red,
// orange, brown, green and blue, on a white ground with soft shadows, four cut by the border.
// The default keeps the eleven inside (two that touch as one object, about two sweets' area)
// and says which four it skipped; the paper's fixed luminance finds none.
TEST(RealPhoto, SweetsOnWhite) {
  const cv::Mat photo = cv::imread(kSamples + "/photos/smarties.png", cv::IMREAD_COLOR);
  ASSERT_FALSE(photo.empty());
  auto calibration = load_calibration(kSamples + "/calib/pca_test1.yaml");
  ASSERT_TRUE(calibration);
  auto found = extract_outlines(photo, *calibration, std::nullopt, VisionOptions{});
  ASSERT_TRUE(found) << found.error().message;
  EXPECT_EQ(found->report.skipped_at_border, 4);
  ASSERT_EQ(found->shapes_mm.size(), 9u);
  // One sweet is about 53 px = 12.2 mm across at 0.23 mm/px: 117 mm².
  int single = 0, pair = 0;
  for (const auto& shape : found->shapes_mm) {
    const double outer = std::abs(geometry::signed_area_mm2(shape.outer));
    single += outer > 100 && outer < 135;
    pair += outer > 200 && outer < 270;
  }
  EXPECT_EQ(single, 8);
  EXPECT_EQ(pair, 1);
  auto paper = extract_outlines(photo, *calibration, std::nullopt, threshold("paper"));
  ASSERT_FALSE(paper);
  EXPECT_EQ(paper.error().kind, VisionFailure::Kind::kNoObject);
}

}  // namespace
}  // namespace scara::compiler
