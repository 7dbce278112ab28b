#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include <set>
#include <string>

#include "compiler/outline/outlines_mm.hpp"

namespace scara::compiler {
namespace {

TEST(VisionOptions, ParseThresholdModes) {
  const VisionOptions d;
  auto hls = parse_threshold("hls:0-255,10-200,0-40", d);
  ASSERT_TRUE(hls) << hls.error();
  EXPECT_EQ(hls->threshold, ThresholdMode::kHls);
  EXPECT_EQ(hls->saturation.min, 10);
  EXPECT_EQ(hls->luminance.max, 40);
  auto grey = parse_threshold("grey:120,light", d);
  ASSERT_TRUE(grey);
  EXPECT_EQ(grey->threshold, ThresholdMode::kGrey);
  EXPECT_EQ(grey->grey_level, 120);
  EXPECT_FALSE(grey->dark_objects);
  EXPECT_EQ(parse_threshold("auto", d)->threshold, ThresholdMode::kAuto);
  EXPECT_EQ(parse_threshold("otsu", d)->threshold, ThresholdMode::kOtsu);
  auto adaptive = parse_threshold("adaptive:31,5", d);
  ASSERT_TRUE(adaptive);
  EXPECT_EQ(adaptive->adaptive_block_px, 31);
  auto paper = parse_threshold("paper", *hls);
  ASSERT_TRUE(paper);
  EXPECT_EQ(paper->luminance.max, 29);
  EXPECT_EQ(paper->hue.max, 184);
}

TEST(VisionOptions, ParseThresholdErrors) {
  const VisionOptions d;
  for (const char* bad : {"", "magic", "hls:0-255,0-255", "hls:0-300,0-255,0-29", "hls:9-3,0-255,0-29", "grey:",
                          "grey:256", "adaptive:30,5", "auto:3", "paper,light"}) {
    auto r = parse_threshold(bad, d);
    EXPECT_FALSE(r) << bad;
    if (!r) {
      EXPECT_NE(r.error().find(std::string("'") + bad + "'"), std::string::npos) << r.error();
      EXPECT_NE(r.error().find("expected"), std::string::npos) << r.error();
    }
  }
}

TEST(VisionOptions, TextRoundTripsThroughSetOption) {
  VisionOptions o;
  o.threshold = ThresholdMode::kAdaptive;
  o.min_area_mm2 = 12.5;
  o.fill_holes = true;
  o.border = BorderPolicy::kKeep;
  o.outline = OutlineMode::kHarris;
  o.dark_objects = false;
  const auto text = vision_options_text(o);
  std::set<std::string> keys;
  VisionOptions rebuilt;
  for (const auto& [key, value] : text) {
    EXPECT_TRUE(keys.insert(key).second) << "duplicate key " << key;
    const auto error = set_vision_option(rebuilt, key, value);
    ASSERT_FALSE(error) << error->describe();
  }
  EXPECT_EQ(vision_options_text(rebuilt), text);
}

TEST(VisionOptions, SetOptionErrors) {
  VisionOptions d;
  const auto unknown = set_vision_option(d, "colour", "red");
  ASSERT_TRUE(unknown);
  EXPECT_EQ(unknown->key, "colour");
  EXPECT_NE(unknown->describe().find("colour: unknown vision option"), std::string::npos) << unknown->describe();
  const std::pair<const char*, const char*> bad[] = {{"min_area_mm2", "-1"},     {"min_area_mm2", "12mm"},
                                                     {"fill_holes", "maybe"},    {"border", "wrap"},
                                                     {"adaptive_block_px", "30"}, {"harris_quality", "1"},
                                                     {"threshold", "grey:300"}};
  for (const auto& [key, value] : bad) {
    const auto error = set_vision_option(d, key, value);
    ASSERT_TRUE(error) << key << "=" << value;
    EXPECT_EQ(error->key, key);
    EXPECT_NE(error->message.find(value), std::string::npos) << error->describe();
  }
  EXPECT_EQ(vision_options_text(d), vision_options_text(VisionOptions{})) << "a refused value changed the options";
  EXPECT_FALSE(set_vision_option(d, "simplify_tolerance_mm", "0"));
  EXPECT_EQ(d.simplify_tolerance_mm, 0.0);
}

// A failure says what and where in one line (the CLI gives it its exit code).
TEST(VisionFailures, DescribeSaysWhatFailed) {
  const cv::Mat blank(120, 160, CV_8UC3, cv::Scalar(200, 200, 200));
  Calibration calibration;
  calibration.px_to_mm = {0.5, 0, 0, 0, 0.5, 100, 0, 0, 1};
  auto empty = extract_outlines(blank, calibration, std::nullopt, VisionOptions{});
  ASSERT_FALSE(empty);
  EXPECT_EQ(empty.error().kind, VisionFailure::Kind::kEmptyMask);
  EXPECT_NE(empty.error().describe().find("selected no pixel"), std::string::npos) << empty.error().describe();
  auto tiny = extract_outlines(cv::Mat(8, 8, CV_8UC3, cv::Scalar(0, 0, 0)), calibration, std::nullopt, VisionOptions{});
  ASSERT_FALSE(tiny);
  EXPECT_EQ(tiny.error().kind, VisionFailure::Kind::kBadImage);
  EXPECT_NE(tiny.error().describe().find("16x16"), std::string::npos) << tiny.error().describe();
  VisionOptions bad;
  bad.open_px = 99;
  auto options = extract_outlines(blank, calibration, std::nullopt, bad);
  ASSERT_FALSE(options);
  EXPECT_EQ(options.error().kind, VisionFailure::Kind::kBadOptions);
  EXPECT_NE(options.error().describe().find("open_px"), std::string::npos);
}

}  // namespace
}  // namespace scara::compiler
