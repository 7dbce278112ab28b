// Target points by OpenCV, indices by the origin marker.
#include "compiler/calibration/target_detect.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>

#include "base/number_text.hpp"

namespace scara::compiler {
namespace {

using scara::concat;
using scara::format_fixed;

// Share of the marker samples that must be dark at the origin corner, and at most at the others.
constexpr double kMarkerDark = 0.8;
constexpr double kMarkerLight = 0.3;

double percentile(std::vector<std::uint8_t> v, double q) {
  const auto k = static_cast<std::ptrdiff_t>(q * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[static_cast<std::size_t>(k)];
}

}  // namespace

Expected<std::vector<TargetPoint>, std::string> find_target(const cv::Mat& grey, const TargetSpec& spec,
                                                             const std::optional<CameraModel>& camera) {
  const cv::Size size(spec.columns, spec.rows);
  std::vector<cv::Point2f> found;
  const bool ok = spec.kind == TargetKind::circles
                      ? cv::findCirclesGrid(grey, size, found, cv::CALIB_CB_SYMMETRIC_GRID)
                      : cv::findChessboardCornersSB(grey, size, found, cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_EXHAUSTIVE |
                                                                         cv::CALIB_CB_ACCURACY);
  const std::string name = concat(spec.kind == TargetKind::circles ? "circles:" : "chessboard:", std::to_string(spec.columns),
                                  "x", std::to_string(spec.rows));
  if (!ok || found.size() != static_cast<std::size_t>(spec.columns * spec.rows))
    return Unexpected(concat("no ", name, " target found"));
  if (spec.kind == TargetKind::chessboard) {
    // Saddle-point refinement in a window of a third of a square (the corners' spacing in px).
    const double spacing = cv::norm(found[1] - found[0]);
    const int half = std::max(2, static_cast<int>(spacing / 3));
    cv::cornerSubPix(grey, found, cv::Size(half, half), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 100, 1e-4));
  }
  std::vector<PointPx> photo_px;
  for (const auto& p : found) photo_px.push_back({p.x, p.y});
  const std::vector<PointPx> ideal = camera ? undistort(*camera, photo_px) : photo_px;

  // Ink and paper levels around the target.
  cv::Rect box = cv::boundingRect(found);
  box &= cv::Rect(0, 0, grey.cols, grey.rows);
  std::vector<std::uint8_t> levels;
  for (int y = box.y; y < box.y + box.height; ++y)
    for (int x = box.x; x < box.x + box.width; ++x) levels.push_back(grey.at<std::uint8_t>(y, x));
  const double threshold = 0.5 * (percentile(levels, 0.05) + percentile(levels, 0.95));

  // OpenCV's order is row by row from one corner; the four readings of it.
  struct Reading {
    bool flip_c, flip_r;
    double dark = 0;
  };
  std::vector<Reading> readings{{false, false}, {true, false}, {false, true}, {true, true}};
  const auto index = [&](const Reading& g, std::size_t k) {
    const int c0 = static_cast<int>(k) % spec.columns, r0 = static_cast<int>(k) / spec.columns;
    return std::pair{g.flip_c ? spec.columns - 1 - c0 : c0, g.flip_r ? spec.rows - 1 - r0 : r0};
  };
  const std::vector<Xy> samples = marker_samples(spec);
  for (Reading& g : readings) {
    std::vector<cv::Point2d> target_mm, px;
    for (std::size_t k = 0; k < found.size(); ++k) {
      const auto [c, r] = index(g, k);
      target_mm.emplace_back(c * spec.pitch_mm, r * spec.pitch_mm);
      px.emplace_back(ideal[k].x_px, ideal[k].y_px);
    }
    const cv::Mat h = cv::findHomography(target_mm, px);
    if (h.empty()) continue;
    std::vector<cv::Point2d> in, out;
    for (const Xy& s : samples) in.emplace_back(s[0], s[1]);
    cv::perspectiveTransform(in, out, h);
    std::vector<PointPx> at;
    for (const auto& p : out) at.push_back({p.x, p.y});
    if (camera) at = distort(*camera, at);
    int dark = 0;
    for (const PointPx& p : at) {
      const int x = static_cast<int>(std::lround(p.x_px)), y = static_cast<int>(std::lround(p.y_px));
      if (x >= 0 && y >= 0 && x < grey.cols && y < grey.rows && grey.at<std::uint8_t>(y, x) < threshold) ++dark;
    }
    g.dark = static_cast<double>(dark) / static_cast<double>(samples.size());
  }
  std::sort(readings.begin(), readings.end(), [](const Reading& a, const Reading& b) { return a.dark > b.dark; });
  if (readings[0].dark < kMarkerDark || readings[1].dark > kMarkerLight)
    return Unexpected(concat("the ", name, " target's origin marker (the L beyond point 0,0) is not dark at exactly one corner (",
                             format_fixed(readings[0].dark, 2), " and ", format_fixed(readings[1].dark, 2),
                             " of its samples): cannot tell which way the target lies"));
  std::vector<TargetPoint> points;
  for (std::size_t k = 0; k < found.size(); ++k) {
    const auto [c, r] = index(readings[0], k);
    points.push_back({c, r, ideal[k]});
  }
  std::sort(points.begin(), points.end(), [](const TargetPoint& a, const TargetPoint& b) { return a.r != b.r ? a.r < b.r : a.c < b.c; });
  return points;
}

}  // namespace scara::compiler
