#include "compiler/toolpath/placement.hpp"

#include <cmath>

namespace scara::compiler {

using geometry::PointMm;
using geometry::RingMm;
using geometry::ShapeMm;

// Shapes whose signed area is below this share of their squared extent have no area to turn
// about: the mean of their points is the centre instead.
constexpr double kDegenerateArea = 1e-12;

PointMm area_centroid(const std::vector<ShapeMm>& shapes) {
  // Shoelace sums relative to a reference vertex, which keeps far-off outlines accurate.
  PointMm ref;
  bool have_ref = false;
  double area2 = 0, cx = 0, cy = 0, mean_x = 0, mean_y = 0;
  std::size_t count = 0;
  auto add_ring = [&](const RingMm& ring) {
    const std::size_t n = ring.points.size();
    if (n == 0) return;
    if (!have_ref) ref = ring.points[0], have_ref = true;
    for (std::size_t i = 0; i < n; ++i) {
      const double x0 = ring.points[i].x_mm - ref.x_mm, y0 = ring.points[i].y_mm - ref.y_mm;
      const double x1 = ring.points[(i + 1) % n].x_mm - ref.x_mm, y1 = ring.points[(i + 1) % n].y_mm - ref.y_mm;
      const double cross = x0 * y1 - x1 * y0;
      area2 += cross;
      cx += (x0 + x1) * cross;
      cy += (y0 + y1) * cross;
      mean_x += x0;
      mean_y += y0;
      ++count;
    }
  };
  for (const ShapeMm& s : shapes) {
    add_ring(s.outer);
    for (const RingMm& h : s.holes) add_ring(h);
  }
  if (count == 0) return {};
  double scale_sq = 0;
  for (const ShapeMm& s : shapes)
    for (const PointMm& p : s.outer.points)
      scale_sq = std::max(scale_sq, std::pow(p.x_mm - ref.x_mm, 2) + std::pow(p.y_mm - ref.y_mm, 2));
  if (std::abs(area2) <= kDegenerateArea * scale_sq)
    return {ref.x_mm + mean_x / static_cast<double>(count), ref.y_mm + mean_y / static_cast<double>(count)};
  return {ref.x_mm + cx / (3 * area2), ref.y_mm + cy / (3 * area2)};
}

PointMm place_point(const Placement& p, PointMm c, PointMm q) {
  const double c_r = std::cos(p.rot_rad), s_r = std::sin(p.rot_rad);
  const double x = p.scale * (q.x_mm - c.x_mm), y = p.scale * (q.y_mm - c.y_mm);
  return {c.x_mm + c_r * x - s_r * y + p.dx_mm, c.y_mm + s_r * x + c_r * y + p.dy_mm};
}

std::vector<ShapeMm> place_shapes(const std::vector<ShapeMm>& shapes, const Placement& placement) {
  const PointMm c = area_centroid(shapes);
  std::vector<ShapeMm> out = shapes;
  for (ShapeMm& s : out) {
    for (PointMm& p : s.outer.points) p = place_point(placement, c, p);
    for (RingMm& h : s.holes)
      for (PointMm& p : h.points) p = place_point(placement, c, p);
  }
  return out;
}

}  // namespace scara::compiler
