// The lens model: undistortion, distortion, canonical text and fingerprint.
#include "compiler/camera/lens.hpp"

#include <opencv2/calib3d.hpp>

#include "base/number_text.hpp"
#include "base/sha256.hpp"

namespace scara::compiler {

using scara::format_shortest;

std::string canonical_text(const CameraModel& m) {
  std::string out = "scara-camera/1\n";
  out += "image_px=" + std::to_string(m.image_width_px) + "x" + std::to_string(m.image_height_px);
  out += "\nfx_px=" + format_shortest(m.fx_px) + "\nfy_px=" + format_shortest(m.fy_px) + "\ncx_px=" + format_shortest(m.cx_px) +
         "\ncy_px=" + format_shortest(m.cy_px) + "\ndistortion=";
  for (std::size_t i = 0; i < m.distortion.size(); ++i) {
    if (i) out += ",";
    out += format_shortest(m.distortion[i]);
  }
  out += "\nrms_px=" + format_shortest(m.rms_px) + "\nimages=" + std::to_string(m.image_count) + "\ntone=" +
         tone_text(m.tone) + "\n";
  return out;
}

std::string fingerprint(const CameraModel& m) { return sha256_hex(canonical_text(m)); }

std::vector<PointPx> undistort(const CameraModel& m, const std::vector<PointPx>& points) {
  if (points.empty()) return {};
  std::vector<cv::Point2d> in;
  in.reserve(points.size());
  for (const PointPx& p : points) in.emplace_back(p.x_px, p.y_px);
  const cv::Matx33d k(m.fx_px, 0, m.cx_px, 0, m.fy_px, m.cy_px, 0, 0, 1);
  const cv::Mat d(1, 5, CV_64F, const_cast<double*>(m.distortion.data()));
  std::vector<cv::Point2d> out;
  // Iterate to convergence (the default 5 iterations leave ~0.01 px at strong distortion).
  cv::undistortPoints(in, out, k, d, cv::noArray(), k,
                      cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-12));
  std::vector<PointPx> result;
  result.reserve(out.size());
  for (const auto& p : out) result.push_back({p.x, p.y});
  return result;
}

std::vector<PointPx> distort(const CameraModel& m, const std::vector<PointPx>& points) {
  const auto& d = m.distortion;  // k1, k2, p1, p2, k3
  std::vector<PointPx> out;
  out.reserve(points.size());
  for (const PointPx& p : points) {
    const double x = (p.x_px - m.cx_px) / m.fx_px, y = (p.y_px - m.cy_px) / m.fy_px;
    const double r2 = x * x + y * y;
    const double radial = 1 + d[0] * r2 + d[1] * r2 * r2 + d[4] * r2 * r2 * r2;
    const double xd = x * radial + 2 * d[2] * x * y + d[3] * (r2 + 2 * x * x);
    const double yd = y * radial + d[2] * (r2 + 2 * y * y) + 2 * d[3] * x * y;
    out.push_back({m.fx_px * xd + m.cx_px, m.fy_px * yd + m.cy_px});
  }
  return out;
}

}  // namespace scara::compiler
