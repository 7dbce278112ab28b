// Lost features: the mask boundary's distances to the outline as the quarter-pixel drawing's
// exact distance transform over the whole bounding box gives them (cv::distanceTransform,
// DIST_MASK_PRECISE), found near each point only. Random rings with spikes cut off, fixed seed.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <numbers>
#include <random>

#include "compiler/vision/checks/outline_vs_mask.hpp"

namespace scara::compiler::vision {
namespace {

// The whole-box computation: the outline drawn at 4x, its distance transform read at each mask point.
std::vector<LostFeature> over_the_whole_box(const std::vector<PointPx>& mask, const RingPx& outline, double max_gap_px) {
  double x0 = 1e18, y0 = 1e18, x1 = -1e18, y1 = -1e18;
  for (const auto* ring : {&mask, &outline.points})
    for (const PointPx& p : *ring) {
      x0 = std::min(x0, p.x_px), y0 = std::min(y0, p.y_px), x1 = std::max(x1, p.x_px), y1 = std::max(y1, p.y_px);
    }
  const double ox = std::floor(x0) - 2, oy = std::floor(y0) - 2;
  const cv::Size size(static_cast<int>((x1 - ox + 2) * 4) + 1, static_cast<int>((y1 - oy + 2) * 4) + 1);
  cv::Mat free_space(size, CV_8U, cv::Scalar(255));
  std::vector<cv::Point> polyline;
  for (const PointPx& p : outline.points) polyline.emplace_back(cvRound((p.x_px - ox) * 4), cvRound((p.y_px - oy) * 4));
  cv::polylines(free_space, polyline, true, cv::Scalar(0), 1, cv::LINE_8);
  cv::Mat distance;
  cv::distanceTransform(free_space, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  auto gap = [&](const PointPx& p) {
    return distance.at<float>(cvRound((p.y_px - oy) * 4), cvRound((p.x_px - ox) * 4)) / 4;
  };
  return runs_away_from_outline(mask, gap, max_gap_px);
}

TEST(LostFeatures, DistancesAreTheWholeBoxTransforms) {
  std::mt19937 random(29);
  std::uniform_real_distribution<double> unit(0, 1);
  int runs = 0;
  for (int trial = 0; trial < 60; ++trial) {
    // A wobbly circle of radius 20-300 px, the mask with spikes of 1-40 px the outline lacks.
    const double radius = 20 + 280 * unit(random), cx = 400 * unit(random), cy = 400 * unit(random);
    const int points = static_cast<int>(2 * std::numbers::pi * radius);
    std::vector<PointPx> mask;
    RingPx outline;
    for (int i = 0; i < points; ++i) {
      const double a = 2 * std::numbers::pi * i / points, r = radius * (1 + 0.05 * std::sin(5 * a + trial));
      const double spike = (i % 97) < 6 ? 1 + 39 * unit(random) : 0;
      mask.push_back({cx + (r + spike) * std::cos(a) + unit(random) - 0.5, cy + (r + spike) * std::sin(a) + unit(random) - 0.5});
      if (i % 3 == 0) outline.points.push_back({cx + r * std::cos(a) + 0.3 * unit(random), cy + r * std::sin(a)});
    }
    const auto expected = over_the_whole_box(mask, outline, 2.5);
    const auto found = lost_features(mask, outline, 2.5);
    ASSERT_EQ(found.size(), expected.size()) << "trial " << trial;
    for (std::size_t k = 0; k < found.size(); ++k) {
      EXPECT_EQ(found[k].depth_px, expected[k].depth_px) << "trial " << trial;
      EXPECT_EQ(found[k].deepest.x_px, expected[k].deepest.x_px) << "trial " << trial;
      EXPECT_EQ(found[k].deepest.y_px, expected[k].deepest.y_px) << "trial " << trial;
    }
    runs += static_cast<int>(found.size());
  }
  EXPECT_GT(runs, 100);  // the comparison saw lost features, not only rings without
}

}  // namespace
}  // namespace scara::compiler::vision
