// Harris-corner outlines (paper section 2.1, step 3): corners by the Harris response
// (Harris & Stephens 1988) through cv::goodFeaturesToTrack, refined to sub-pixel with
// cv::cornerSubPix (Förstner-style least squares on the gradients), then each ring's
// corners are ordered by the index of the nearest boundary pixel along the ring.
#include "compiler/vision/harris_outline.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace scara::compiler::vision {

std::vector<cv::Point2f> harris_corners(const cv::Mat& grey, const std::vector<std::vector<cv::Point>>& rings,
                                        const VisionOptions& o) {
  cv::Mat band = cv::Mat::zeros(grey.size(), CV_8U);
  const int thickness = 2 * static_cast<int>(std::ceil(o.harris_max_offset_px)) + 1;
  cv::polylines(band, rings, true, cv::Scalar(255), thickness);
  std::vector<cv::Point2f> corners;
  cv::goodFeaturesToTrack(grey, corners, 1000, o.harris_quality, o.harris_min_distance_px, band, 5,
                          /*useHarrisDetector=*/true, 0.04);
  if (corners.empty()) return corners;
  cv::cornerSubPix(grey, corners, cv::Size(4, 4), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 40, 1e-3));
  return corners;
}

std::optional<RingPx> harris_polygon(const std::vector<cv::Point>& ring, const std::vector<cv::Point2f>& corners,
                                     const VisionOptions& o) {
  std::vector<std::pair<std::size_t, cv::Point2f>> on_ring;
  for (const cv::Point2f& c : corners) {
    double best = 1e18;
    std::size_t best_index = 0;
    for (std::size_t i = 0; i < ring.size(); ++i) {
      const double d = std::hypot(c.x - ring[i].x, c.y - ring[i].y);
      if (d < best) {
        best = d;
        best_index = i;
      }
    }
    if (best <= o.harris_max_offset_px) on_ring.emplace_back(best_index, c);
  }
  if (on_ring.size() < 3) return std::nullopt;
  std::stable_sort(on_ring.begin(), on_ring.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  RingPx polygon;
  for (const auto& [index, c] : on_ring) polygon.points.push_back({c.x, c.y});
  return polygon;
}

}  // namespace scara::compiler::vision
