// Lines through stretches of a ring (see edge_lines.hpp).
#include "compiler/vision/corners/edge_lines.hpp"

#include <algorithm>
#include <cmath>

namespace scara::compiler::vision {

std::optional<EdgeLine> line_through(const std::vector<PointPx>& p, const std::vector<std::size_t>& used, PointPx from,
                                     PointPx to, std::size_t min_points) {
  if (used.size() < std::max<std::size_t>(min_points, 2) || distance_px(p[used.front()], p[used.back()]) < 2.5) return std::nullopt;
  double mx = 0, my = 0;
  for (std::size_t i : used) {
    mx += p[i].x_px;
    my += p[i].y_px;
  }
  mx /= static_cast<double>(used.size());
  my /= static_cast<double>(used.size());
  double sxx = 0, sxy = 0, syy = 0;
  for (std::size_t i : used) {
    const double x = p[i].x_px - mx, y = p[i].y_px - my;
    sxx += x * x;
    sxy += x * y;
    syy += y * y;
  }
  const double angle = 0.5 * std::atan2(2 * sxy, sxx - syy);
  EdgeLine line{mx, my, std::cos(angle), std::sin(angle), 0, used.front(), used.back()};
  if ((to.x_px - from.x_px) * line.dx + (to.y_px - from.y_px) * line.dy < 0) {
    line.dx = -line.dx;
    line.dy = -line.dy;
  }
  double sum2 = 0;
  for (std::size_t i : used) {
    const double d = (p[i].x_px - mx) * line.dy - (p[i].y_px - my) * line.dx;
    sum2 += d * d;
  }
  line.rms_px = std::sqrt(sum2 / static_cast<double>(used.size()));
  line.count = used.size();
  double along2 = 0;
  for (std::size_t i : used) {
    const double t = (p[i].x_px - mx) * line.dx + (p[i].y_px - my) * line.dy;
    along2 += t * t;
  }
  line.spread_px = std::sqrt(along2 / static_cast<double>(used.size()));
  return line;
}

std::vector<double> arc_lengths(const std::vector<PointPx>& p, std::size_t a, std::size_t b) {
  const std::size_t n = p.size();
  const std::size_t span = (b + n - a) % n;
  std::vector<double> arc(span + 1, 0.0);
  for (std::size_t k = 1; k <= span; ++k) arc[k] = arc[k - 1] + distance_px(p[(a + k - 1) % n], p[(a + k) % n]);
  return arc;
}

std::optional<EdgeLine> fit_edge_line(const std::vector<PointPx>& p, std::size_t a, std::size_t b, double trim) {
  const std::vector<double> arc = arc_lengths(p, a, b);
  const double length = arc.back();
  std::vector<std::size_t> used;
  for (std::size_t k = 0; k < arc.size(); ++k)
    if (arc[k] > trim && length - arc[k] > trim) used.push_back((a + k) % p.size());
  return line_through(p, used, p[a], p[b]);
}

double lateral_error_px(const EdgeLine& line, double along_px) {
  if (line.count == 0 || line.spread_px <= 0) return 0;
  const double t = along_px / line.spread_px;
  return line.rms_px * std::sqrt((1 + t * t) / static_cast<double>(line.count));
}

std::optional<PointPx> intersect(const EdgeLine& in, const EdgeLine& out) {
  const double det = in.dx * (-out.dy) - in.dy * (-out.dx);
  if (std::abs(det) < 1e-9) return std::nullopt;
  const double rx = out.cx_px - in.cx_px, ry = out.cy_px - in.cy_px;
  const double u = (rx * (-out.dy) - ry * (-out.dx)) / det;
  return PointPx{in.cx_px + u * in.dx, in.cy_px + u * in.dy};
}

double turn_rad(const EdgeLine& a, const EdgeLine& b) {
  return std::atan2(a.dx * b.dy - a.dy * b.dx, a.dx * b.dx + a.dy * b.dy);
}

}  // namespace scara::compiler::vision
