// The vision stage works on objects' bounding boxes and row strips instead of whole-photo
// images: these tests compute the whole-photo versions with plain OpenCV calls and check that
// the restricted work gives the same numbers, also where an object touches the photo's border.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "compiler/vision/corners/harris_outline.hpp"
#include "compiler/vision/mask/mask.hpp"
#include "compiler/vision/edges/subpixel_edges.hpp"
#include "synthetic_photo.hpp"

namespace scara::compiler::vision {
namespace {

// A colour photo with a quadrilateral in the middle, a triangle cut by the top-left corner
// and a reddish disc, blurred, with noise (fixed seed).
cv::Mat test_photo() {
  cv::Mat photo(240, 320, CV_8UC3, cv::Scalar(205, 210, 200));
  const std::vector<std::vector<cv::Point>> dark = {
      {{120, 60}, {230, 80}, {210, 180}, {110, 150}},
      {{-20, -10}, {70, -5}, {-5, 60}},
  };
  cv::fillPoly(photo, dark, cv::Scalar(40, 45, 50));
  cv::circle(photo, {270, 190}, 30, cv::Scalar(60, 60, 150), cv::FILLED);
  return testing::blurred_with_noise(photo, 1.0, 3, 11);
}

cv::Mat grey_of(const cv::Mat& photo) {
  cv::Mat grey;
  cv::cvtColor(photo, grey, cv::COLOR_BGR2GRAY);
  return grey;
}

cv::Mat dark_mask(const cv::Mat& grey) {
  cv::Mat mask;
  cv::threshold(grey, mask, 0, 255, cv::THRESH_BINARY_INV | cv::THRESH_OTSU);
  return mask;
}

TEST(RegionEquivalence, OutwardDirectionsOverABoxEqualTheWholePhotos) {
  const cv::Mat grey = grey_of(test_photo());
  const cv::Mat mask = dark_mask(grey);
  cv::Mat soft, whole_x, whole_y;
  mask.convertTo(soft, CV_32F, 1.0 / 255.0);
  cv::GaussianBlur(soft, soft, cv::Size(0, 0), 2.0);
  cv::Sobel(soft, whole_x, CV_32F, 1, 0, 3, -1.0);
  cv::Sobel(soft, whole_y, CV_32F, 0, 1, 3, -1.0);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  ASSERT_GE(contours.size(), 2u);
  bool at_border = false;
  for (const auto& contour : contours) {
    const cv::Rect box = cv::boundingRect(contour);
    at_border = at_border || box.x == 0 || box.y == 0;
    const EdgeField field = edge_field(grey, mask, box);
    double worst = 0;
    for (const cv::Point& p : contour) {
      const cv::Point q = p - field.origin;
      worst = std::max({worst, static_cast<double>(std::abs(field.outward_x.at<float>(q) - whole_x.at<float>(p))),
                        static_cast<double>(std::abs(field.outward_y.at<float>(q) - whole_y.at<float>(p)))});
    }
    EXPECT_LT(worst, 1e-6) << "box at " << box.x << ", " << box.y;
  }
  EXPECT_TRUE(at_border);
}

TEST(RegionEquivalence, StripwiseHlsMaskEqualsTheWholePhotoTest) {
  const cv::Mat photo = test_photo();
  for (const bool equalize : {false, true}) {
    VisionOptions o;
    o.threshold = ThresholdMode::kHls;
    o.open_px = o.close_px = 0;
    o.equalize = equalize;
    o.hue = {170, 255};  // reds, on OpenCV's 0-180 scale 120-180
    const int hue_min = 120, hue_max = 180;
    o.luminance = {0, 130};
    o.saturation = {0, 255};
    o.hue_min_chroma = 30;
    cv::Mat hls;
    cv::cvtColor(photo, hls, cv::COLOR_BGR2HLS);
    if (equalize) {
      std::vector<cv::Mat> channels;
      cv::split(hls, channels);
      cv::equalizeHist(channels[1], channels[1]);
      cv::merge(channels, hls);
    }
    cv::Mat expected, hue_ok, chroma, high, low;
    cv::inRange(hls, cv::Scalar(0, o.luminance.min, o.saturation.min),
                cv::Scalar(180, o.luminance.max, o.saturation.max), expected);
    cv::inRange(hls, cv::Scalar(hue_min, 0, 0), cv::Scalar(hue_max, 255, 255), hue_ok);
    std::vector<cv::Mat> bgr;
    cv::split(photo, bgr);
    cv::max(cv::max(bgr[0], bgr[1]), bgr[2], high);
    cv::min(cv::min(bgr[0], bgr[1]), bgr[2], low);
    cv::subtract(high, low, chroma);
    cv::bitwise_or(hue_ok, chroma < o.hue_min_chroma, hue_ok);
    cv::bitwise_and(expected, hue_ok, expected);
    const cv::Mat mask = object_mask(photo, grey_of(photo), o).mask;
    EXPECT_GT(cv::countNonZero(expected), 1000);
    EXPECT_EQ(cv::norm(mask, expected, cv::NORM_L1), 0) << "equalize " << equalize;
  }
}

TEST(RegionEquivalence, HarrisCornersNearTheRingsEqualTheWholePhotos) {
  const cv::Mat grey = grey_of(test_photo());
  const cv::Mat mask = dark_mask(grey);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  VisionOptions o;
  const int thickness = 2 * static_cast<int>(std::ceil(o.harris_max_offset_px)) + 1;
  cv::Mat band = cv::Mat::zeros(grey.size(), CV_8U);
  cv::polylines(band, contours, true, cv::Scalar(255), thickness);
  std::vector<cv::Point2f> expected;
  cv::goodFeaturesToTrack(grey, expected, 1000, o.harris_quality, o.harris_min_distance_px, band, 5, true, 0.04);
  cv::cornerSubPix(grey, expected, cv::Size(4, 4), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 40, 1e-3));
  const std::vector<cv::Point2f> corners = harris_corners(grey, contours, o);
  ASSERT_GE(expected.size(), 4u);
  ASSERT_EQ(corners.size(), expected.size());
  for (std::size_t i = 0; i < corners.size(); ++i) {
    EXPECT_NEAR(corners[i].x, expected[i].x, 1e-4) << "corner " << i;
    EXPECT_NEAR(corners[i].y, expected[i].y, 1e-4) << "corner " << i;
  }
}

}  // namespace
}  // namespace scara::compiler::vision
