// Real photos from real cameras (samples/real-photos): printed dots and ArUco markers on desks,
// with keyboards, mouse pads and lamps around them. The default options find the features of
// every photo, and a mode that finds nothing names the mode to try.
#include <gtest/gtest.h>

#include "compiler/outline/outlines_mm.hpp"
#include "real_photos.hpp"

namespace scara::compiler {
namespace {

const std::string kSamples = SCARA_SAMPLES_DIR;

// One photo of each kind (real_photo_bench runs them all): dots beside a keyboard that covers
// half the photo, and markers with a black mouse on the board.
TEST(RealPhotos, TheDefaultFindsTheFeaturesOfEachKind) {
  const auto photos = testing::real_photos(kSamples);
  ASSERT_EQ(photos.size(), 10u);
  for (const testing::RealPhoto& photo : photos) {
    if (photo.path.find("grid_05") == std::string::npos && photo.path.find("chocclusion") == std::string::npos) continue;
    const auto score = testing::score_real_photo(kSamples, photo, VisionOptions{});
    ASSERT_TRUE(score.succeeded) << photo.path << ": " << score.failure;
    EXPECT_GE(score.found, 0.95 * score.features) << photo.path << ": " << score.found << " of " << score.features;
  }
}

TEST(RealPhotos, AnAutoMaskOfNothingNamesTheOtherModes) {
  const cv::Mat blank(120, 160, CV_8UC3, cv::Scalar(200, 200, 200));
  Calibration calibration;
  calibration.px_to_mm = {0.5, 0, 0, 0, 0.5, 100, 0, 0, 1};
  const auto empty = extract_outlines(blank, calibration, std::nullopt, VisionOptions{});
  ASSERT_FALSE(empty);
  EXPECT_EQ(empty.error().message.find("try --threshold auto"), std::string::npos) << empty.error().message;
  EXPECT_NE(empty.error().message.find("--threshold otsu"), std::string::npos) << empty.error().message;
}

}  // namespace
}  // namespace scara::compiler
