// The vision stage's work: its fits' budget grows with the photo's size, not with what it
// shows, and its threads change nothing in its output.
#include <gtest/gtest.h>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <random>
#include <string>

#include "compiler/calibration/calibration.hpp"
#include "compiler/cli/failure_exit_codes.hpp"
#include "compiler/outline/outlines_mm.hpp"
#include "base/exit_codes.hpp"

namespace scara::compiler {
namespace {

const std::string kSamples = SCARA_SAMPLES_DIR;

// A 1280x720 photo of random 6 px colour blocks (fixed seed): every block boundary a hairpin or
// a corner to fit, hours of fitting without a budget.
cv::Mat colour_blocks() {
  cv::Mat photo(720, 1280, CV_8UC3);
  std::mt19937 random(26);
  std::uniform_int_distribution<int> level(0, 255);
  for (int y = 0; y < photo.rows; y += 6)
    for (int x = 0; x < photo.cols; x += 6)
      cv::rectangle(photo, cv::Rect(x, y, 6, 6), cv::Scalar(level(random), level(random), level(random)), cv::FILLED);
  return photo;
}

TEST(WorkBudget, ColourBlocksAreRefusedInSeconds) {
  auto calibration = load_calibration(kSamples + "/calib/reference-camera.yaml");
  ASSERT_TRUE(calibration);
  VisionOptions options;
  options.threshold = ThresholdMode::kOtsu;  // the default finds no object against this ground
  const auto found = extract_outlines(colour_blocks(), *calibration, std::nullopt, options);
  ASSERT_FALSE(found) << "fitted within the budget: " << found->report.fit_evaluations << " evaluations";
  EXPECT_EQ(found.error().kind, VisionFailure::Kind::kOutlineFailed);
  EXPECT_NE(found.error().message.find("more model fitting than a 1280x720 px photo is allowed"), std::string::npos)
      << found.error().message;
  EXPECT_EQ(cli::exit_code(found.error()), kExitNothingFound);
}

// The same photo's outlines, point for point, on one thread and on two.
void expect_same_on_one_and_two_threads(const std::string& photo_name, const std::string& calib_name) {
  const cv::Mat photo = cv::imread(kSamples + "/photos/" + photo_name, cv::IMREAD_COLOR);
  ASSERT_FALSE(photo.empty());
  auto calibration = load_calibration(kSamples + "/calib/" + calib_name);
  ASSERT_TRUE(calibration);
  const int threads = cv::getNumThreads();
  cv::setNumThreads(1);
  const auto one = extract_outlines(photo, *calibration, std::nullopt, VisionOptions{});
  cv::setNumThreads(2);
  const auto two = extract_outlines(photo, *calibration, std::nullopt, VisionOptions{});
  cv::setNumThreads(threads);
  ASSERT_TRUE(one && two);
  EXPECT_EQ(one->report.notes, two->report.notes);
  EXPECT_EQ(one->report.checks, two->report.checks);
  ASSERT_EQ(one->shapes_px.size(), two->shapes_px.size());
  for (std::size_t s = 0; s < one->shapes_px.size(); ++s) {
    ASSERT_EQ(one->shapes_px[s].holes.size(), two->shapes_px[s].holes.size());
    const auto same = [](const RingPx& a, const RingPx& b) {
      if (a.points.size() != b.points.size()) return false;
      for (std::size_t i = 0; i < a.points.size(); ++i)
        if (a.points[i].x_px != b.points[i].x_px || a.points[i].y_px != b.points[i].y_px) return false;
      return true;
    };
    EXPECT_TRUE(same(one->shapes_px[s].outer, two->shapes_px[s].outer)) << photo_name << " shape " << s;
    for (std::size_t h = 0; h < one->shapes_px[s].holes.size(); ++h)
      EXPECT_TRUE(same(one->shapes_px[s].holes[h], two->shapes_px[s].holes[h])) << photo_name << " shape " << s;
  }
}

TEST(VisionThreads, SeveralObjectsAreTheSameOnOneAndTwoThreads) {
  expect_same_on_one_and_two_threads("several-objects.jpg", "reference-camera.yaml");
}

TEST(VisionThreads, OneObjectWithManyCornersIsTheSameOnOneAndTwoThreads) {
  expect_same_on_one_and_two_threads("pca_test1.jpg", "pca_test1.yaml");
}

}  // namespace
}  // namespace scara::compiler
