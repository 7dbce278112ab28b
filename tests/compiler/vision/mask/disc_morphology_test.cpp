// The row-by-row disc dilation and erosion equal OpenCV's with the elliptic element, and the
// breadth-first growth the repeated 3 x 3 dilation, pixel for pixel.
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

// The growth as mid_level_mask did it before: a 3 x 3 dilation cut to `within`, until it stops
// changing or `steps` times.
cv::Mat grown_by_dilation(const cv::Mat& seeds, const cv::Mat& within, int steps) {
  cv::Mat grown = seeds.clone();
  const cv::Mat square = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3));
  for (int i = 0; i < steps; ++i) {
    cv::Mat next;
    cv::dilate(grown, next, square);
    next &= within;
    if (cv::countNonZero(next != grown) == 0) break;
    grown = next;
  }
  return grown;
}

// A winding corridor (walls of random lines and blobs) grown from a few seeds, with step limits
// that stop the growth part way and that let it fill every reachable pixel.
TEST(GrownWithin, EqualsRepeatedSquareDilation) {
  cv::RNG rng(28);
  for (int trial = 0; trial < 40; ++trial) {
    const cv::Size size(rng.uniform(1, 80), rng.uniform(1, 60));
    cv::Mat within;
    cv::bitwise_not(random_mask(rng, size), within);
    for (int i = 0; i < 3; ++i)
      cv::line(within, {rng.uniform(0, size.width), rng.uniform(0, size.height)},
               {rng.uniform(0, size.width), rng.uniform(0, size.height)}, 0, 1);
    cv::Mat seeds = cv::Mat::zeros(size, CV_8U);
    for (int i = 0; i < 3; ++i) seeds.at<std::uint8_t>(rng.uniform(0, size.height), rng.uniform(0, size.width)) = 255;
    seeds &= within;
    for (const int steps : {0, 1, 3, 10, 1000}) {
      EXPECT_EQ(differing(grown_within(seeds, within, steps), grown_by_dilation(seeds, within, steps)), 0)
          << "trial " << trial << " steps " << steps;
    }
  }
}

}  // namespace
}  // namespace scara::compiler::vision
