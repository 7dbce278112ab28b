// Strokes through the lens and the plane mapping (see strokes_mm.hpp).
#include "compiler/outline/strokes_mm.hpp"

#include <cmath>

namespace scara::compiler {

std::vector<StrokeMm> strokes_to_mm(const std::vector<StrokePx>& strokes, const Calibration& calibration,
                                    const std::optional<CameraModel>& camera) {
  std::vector<StrokeMm> out;
  for (const StrokePx& s : strokes) {
    const std::vector<PointPx> px = camera ? undistort(*camera, s.points) : s.points;
    StrokeMm m;
    m.closed = s.closed;
    for (std::size_t i = 0; i < px.size(); ++i) {
      const PointPx a = px[i > 0 ? i - 1 : i], b = px[i + 1 < px.size() ? i + 1 : i];
      double tx = b.x_px - a.x_px, ty = b.y_px - a.y_px;
      const double n = std::hypot(tx, ty);
      if (n > 0) {  // the unit tangent, (1, 0) where a stroke has none
        tx *= 1 / n, ty *= 1 / n;
      } else {
        tx = 0, ty = 0;
      }
      if (std::hypot(tx, ty) == 0) tx = 1, ty = 0;
      const double h = 0.5 * s.width_px[i];
      const geometry::PointMm centre = px_to_mm(calibration, px[i]);
      const geometry::PointMm left = px_to_mm(calibration, {px[i].x_px - ty * h, px[i].y_px + tx * h});
      const geometry::PointMm right = px_to_mm(calibration, {px[i].x_px + ty * h, px[i].y_px - tx * h});
      m.points.push_back(centre);
      m.width_mm.push_back(std::hypot(left.x_mm - right.x_mm, left.y_mm - right.y_mm));
    }
    out.push_back(std::move(m));
  }
  return out;
}

}  // namespace scara::compiler
