// The row-by-row disc dilation and erosion equal OpenCV's with the elliptic element, pixel for pixel.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "compiler/vision/mask/disc_morphology.hpp"

namespace scara::compiler::vision {
namespace {

cv::Mat disc(int radius) { return cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * radius + 1, 2 * radius + 1)); }

// Sparse dots, blobs and thin lines over the whole mask, some on its edges.
cv::Mat random_mask(cv::RNG& rng, cv::Size size) {
  cv::Mat mask = cv::Mat::zeros(size, CV_8U);
  for (int i = 0; i < 12; ++i)
    mask.at<std::uint8_t>(rng.uniform(0, size.height), rng.uniform(0, size.width)) = 255;
  for (int i = 0; i < 4; ++i)
    cv::circle(mask, {rng.uniform(-5, size.width + 5), rng.uniform(-5, size.height + 5)}, rng.uniform(1, 15), 255, cv::FILLED);
  for (int i = 0; i < 3; ++i)
    cv::line(mask, {rng.uniform(0, size.width), rng.uniform(0, size.height)},
             {rng.uniform(0, size.width), rng.uniform(0, size.height)}, 255, rng.uniform(1, 3));
  mask.row(0).colRange(0, size.width / 3).setTo(255);
  mask.col(size.width - 1).rowRange(size.height / 2, size.height).setTo(255);
  return mask;
}

int differing(const cv::Mat& a, const cv::Mat& b) { return cv::countNonZero(a != b); }

// Every radius the masks use (3, 4, 8, the mid-level reach 16) and the ones around them.
TEST(DiscMorphology, DilationEqualsOpenCvsEllipse) {
  cv::RNG rng(26);
  for (int radius = 1; radius <= 24; ++radius)
    for (int trial = 0; trial < 4; ++trial) {
      const cv::Mat mask = random_mask(rng, {rng.uniform(1, 90), rng.uniform(1, 70)});
      cv::Mat expected;
      cv::dilate(mask, expected, disc(radius));
      EXPECT_EQ(differing(dilated_by_disc(mask, radius), expected), 0) << "radius " << radius << " size " << mask.size();
    }
}

TEST(DiscMorphology, ErosionEqualsOpenCvsEllipse) {
  cv::RNG rng(27);
  for (int radius = 1; radius <= 24; ++radius)
    for (int trial = 0; trial < 4; ++trial) {
      cv::Mat mask = random_mask(rng, {rng.uniform(1, 90), rng.uniform(1, 70)});
      if (trial % 2) cv::bitwise_not(mask, mask);  // mostly set: holes and edges to erode from
      cv::Mat expected;
      cv::erode(mask, expected, disc(radius));
      EXPECT_EQ(differing(eroded_by_disc(mask, radius), expected), 0) << "radius " << radius << " size " << mask.size();
    }
}

// An empty and a full mask: nothing reached, and everything kept up to the edge.
TEST(DiscMorphology, EmptyAndFullMasks) {
  const cv::Mat empty = cv::Mat::zeros(20, 30, CV_8U), full(20, 30, CV_8U, cv::Scalar(255));
  EXPECT_EQ(cv::countNonZero(dilated_by_disc(empty, 5)), 0);
  EXPECT_EQ(cv::countNonZero(eroded_by_disc(full, 5)), 600);
  EXPECT_EQ(cv::countNonZero(eroded_by_disc(empty, 5)), 0);
}

}  // namespace
}  // namespace scara::compiler::vision
