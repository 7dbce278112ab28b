// Harris-corner outlines (paper section 2.1, step 3): corners by the Harris response
// (Harris & Stephens 1988) through cv::goodFeaturesToTrack, refined to sub-pixel with
// cv::cornerSubPix (Förstner-style least squares on the gradients), then each ring's
// corners are ordered by the index of the nearest boundary pixel along the ring.
#include "compiler/vision/corners/harris_outline.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "compiler/vision/corners/edge_lines.hpp"
#include "robot/units.hpp"

namespace scara::compiler::vision {

std::vector<cv::Point2f> harris_corners(const cv::Mat& grey, const std::vector<std::vector<cv::Point>>& rings,
                                        const VisionOptions& o) {
  const int thickness = 2 * static_cast<int>(std::ceil(o.harris_max_offset_px)) + 1;
  // Only the rings' bounding box, with a margin for the band, the Harris block (5 px), its
  // Sobel (3 px) and the 3x3 local-maximum test, so that in the band the response is the
  // whole photo's.
  cv::Rect box;
  for (const auto& ring : rings) box |= cv::boundingRect(ring);
  const int margin = thickness / 2 + 8;
  const cv::Rect roi =
      cv::Rect(box.x - margin, box.y - margin, box.width + 2 * margin, box.height + 2 * margin) &
      cv::Rect(0, 0, grey.cols, grey.rows);
  std::vector<std::vector<cv::Point>> shifted = rings;
  for (auto& ring : shifted)
    for (cv::Point& p : ring) p -= roi.tl();
  cv::Mat band = cv::Mat::zeros(roi.size(), CV_8U);
  cv::polylines(band, shifted, true, cv::Scalar(255), thickness);
  std::vector<cv::Point2f> corners;
  cv::goodFeaturesToTrack(grey(roi), corners, 1000, o.harris_quality, o.harris_min_distance_px, band, 5,
                          /*useHarrisDetector=*/true, 0.04);
  for (cv::Point2f& c : corners) c += cv::Point2f(static_cast<float>(roi.x), static_cast<float>(roi.y));
  if (corners.empty()) return corners;
  cv::cornerSubPix(grey, corners, cv::Size(4, 4), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 40, 1e-3));
  return corners;
}

std::optional<RingPx> harris_polygon(const RingPx& refined, const std::vector<cv::Point2f>& corners,
                                     const VisionOptions& o) {
  const auto& ring = refined.points;
  std::vector<std::pair<std::size_t, cv::Point2f>> on_ring;
  for (const cv::Point2f& c : corners) {
    double best = 1e18;
    std::size_t best_index = 0;
    for (std::size_t i = 0; i < ring.size(); ++i) {
      const double d = distance_px({c.x, c.y}, ring[i]);
      if (d < best) {
        best = d;
        best_index = i;
      }
    }
    if (best <= o.harris_max_offset_px) on_ring.emplace_back(best_index, c);
  }
  std::stable_sort(on_ring.begin(), on_ring.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  on_ring.erase(std::unique(on_ring.begin(), on_ring.end(),
                            [](const auto& a, const auto& b) { return a.first == b.first; }),
                on_ring.end());
  const std::size_t k = on_ring.size();
  if (k < 3) return std::nullopt;
  // Lines through the refined outline between consecutive corners.
  std::vector<std::optional<EdgeLine>> edges(k);
  for (std::size_t e = 0; e < k; ++e) {
    edges[e] = fit_edge_line(ring, on_ring[e].first, on_ring[(e + 1) % k].first, 4.0);
    if (edges[e] && edges[e]->rms_px > 0.25) edges[e].reset();
  }
  constexpr double kMinTurnRad = robot::deg_to_rad(10);
  RingPx polygon;
  for (std::size_t c = 0; c < k; ++c) {
    PointPx vertex{on_ring[c].second.x, on_ring[c].second.y};
    const auto& in = edges[(c + k - 1) % k];
    const auto& out = edges[c];
    if (in && out && std::abs(turn_rad(*in, *out)) >= kMinTurnRad) {
      if (const auto x = intersect(*in, *out);
          x && distance_px(*x, vertex) <= o.harris_max_offset_px)
        vertex = *x;
    }
    polygon.points.push_back(vertex);
  }
  // The polygon must follow the outline: every refined point more than 4 px from the
  // corners lies within harris_max_deviation_px of its edge (else it is not polygonal here).
  const std::size_t n = ring.size();
  for (std::size_t e = 0; e < k; ++e) {
    const PointPx a = polygon.points[e];
    const PointPx b = polygon.points[(e + 1) % k];
    const double length = distance_px(a, b);
    if (length == 0) return std::nullopt;
    for (std::size_t i = on_ring[e].first; i != on_ring[(e + 1) % k].first; i = (i + 1) % n) {
      const PointPx p = ring[i];
      if (distance_px(p, a) < 4 || distance_px(p, b) < 4) continue;
      const double d = std::abs((p.x_px - a.x_px) * (b.y_px - a.y_px) - (p.y_px - a.y_px) * (b.x_px - a.x_px)) / length;
      if (d > o.harris_max_deviation_px) return std::nullopt;
    }
  }
  return polygon;
}

}  // namespace scara::compiler::vision
