// The mid-level mask moves each object on its own, on all cores: the mask and its figures are the
// same whatever the thread count, also where objects stand a few px apart and touch the border.
#include <gtest/gtest.h>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include <vector>

#include "compiler/vision/mask/mid_level_mask.hpp"
#include "synthetic_photo.hpp"

namespace scara::compiler::vision {
namespace {

// Dark parts on a light ground, blurred, with noise (fixed seed): two blocks 3 px apart, one with
// a 2 px slot and one with a 2 px spike, a disc cut by the right border, a bar along the top one.
cv::Mat test_grey() {
  cv::Mat grey(200, 260, CV_8U, cv::Scalar(200));
  cv::rectangle(grey, cv::Rect(30, 40, 60, 70), cv::Scalar(50), cv::FILLED);
  cv::rectangle(grey, cv::Rect(93, 40, 50, 70), cv::Scalar(50), cv::FILLED);
  cv::rectangle(grey, cv::Rect(110, 40, 2, 40), cv::Scalar(200), cv::FILLED);  // slot
  cv::rectangle(grey, cv::Rect(60, 110, 2, 25), cv::Scalar(50), cv::FILLED);   // spike
  cv::circle(grey, {250, 120}, 30, cv::Scalar(60), cv::FILLED);
  cv::rectangle(grey, cv::Rect(150, 0, 80, 12), cv::Scalar(55), cv::FILLED);
  return testing::blurred_with_noise(grey, 1.2, 2, 26);
}

struct Moved {
  cv::Mat mask;
  MidLevelStats stats;
};

Moved moved_with_threads(int threads) {
  const cv::Mat grey = test_grey();
  cv::Mat first;  // a dark threshold that stops short of the blurred edges and tips
  cv::threshold(grey, first, 80, 255, cv::THRESH_BINARY_INV);
  const int before = cv::getNumThreads();
  cv::setNumThreads(threads);
  Moved m;
  m.mask = mid_level_mask(first, grey, true, 16, m.stats);
  cv::setNumThreads(before);
  return m;
}

TEST(MidLevelMask, SameMaskWhateverTheThreadCount) {
  const Moved one = moved_with_threads(1), two = moved_with_threads(2), again = moved_with_threads(2);
  EXPECT_GE(one.stats.objects, 4);  // every part moved, so the comparison sees the per-object work
  EXPECT_GT(one.stats.pixels_added, 0);
  for (const Moved* other : {&two, &again}) {
    EXPECT_EQ(cv::countNonZero(one.mask != other->mask), 0);
    EXPECT_EQ(one.stats.objects, other->stats.objects);
    EXPECT_EQ(one.stats.pixels_added, other->stats.pixels_added);
    EXPECT_EQ(one.stats.pixels_removed, other->stats.pixels_removed);
  }
}

}  // namespace
}  // namespace scara::compiler::vision
