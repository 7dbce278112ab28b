#include "compiler/vision/strokes/stroke_corners.hpp"
#include "robot/units.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

namespace scara::compiler::vision {
namespace {

struct Line {
  double cx = 0, cy = 0, dx = 1, dy = 0, rms = 0;
};

// Total-least-squares line through points[first..last] (indices modulo n).
std::optional<Line> fit(const std::vector<PointPx>& p, long first, long last) {
  const long n = static_cast<long>(p.size());
  if (last - first + 1 < 4) return std::nullopt;
  double sx = 0, sy = 0;
  for (long i = first; i <= last; ++i) sx += p[static_cast<std::size_t>((i % n + n) % n)].x_px, sy += p[static_cast<std::size_t>((i % n + n) % n)].y_px;
  const double m = static_cast<double>(last - first + 1);
  Line l{sx / m, sy / m};
  double xx = 0, xy = 0, yy = 0;
  for (long i = first; i <= last; ++i) {
    const PointPx& q = p[static_cast<std::size_t>((i % n + n) % n)];
    xx += (q.x_px - l.cx) * (q.x_px - l.cx), xy += (q.x_px - l.cx) * (q.y_px - l.cy), yy += (q.y_px - l.cy) * (q.y_px - l.cy);
  }
  const double angle = 0.5 * std::atan2(2 * xy, xx - yy);
  l.dx = std::cos(angle), l.dy = std::sin(angle);
  double r2 = 0;
  for (long i = first; i <= last; ++i) {
    const PointPx& q = p[static_cast<std::size_t>((i % n + n) % n)];
    const double d = -(q.x_px - l.cx) * l.dy + (q.y_px - l.cy) * l.dx;
    r2 += d * d;
  }
  l.rms = std::sqrt(r2 / m);
  return l;
}

}  // namespace

int sharpen_stroke_corners(std::vector<PointPx>& points, std::vector<double>& widths, bool closed,
                           const StrokeCornerTuning& t) {
  const long n = static_cast<long>(points.size());
  const long k = std::max(2L, std::lround(t.trim_px));
  const long run = std::max(4L, std::lround(t.fit_px));
  if (n < 2 * (k + run) + 1) return 0;
  auto at = [&](long i) -> const PointPx& { return points[static_cast<std::size_t>((i % n + n) % n)]; };
  std::vector<double> turn(static_cast<std::size_t>(n), 0);
  const long lo = closed ? 0 : k, hi = closed ? n : n - k;
  for (long i = lo; i < hi; ++i) {
    const double ax = at(i).x_px - at(i - k).x_px, ay = at(i).y_px - at(i - k).y_px;
    const double bx = at(i + k).x_px - at(i).x_px, by = at(i + k).y_px - at(i).y_px;
    turn[static_cast<std::size_t>(i)] = std::abs(std::atan2(ax * by - ay * bx, ax * bx + ay * by));
  }
  const double min_turn = robot::deg_to_rad(t.min_turn_deg);
  struct Corner {
    long centre;
    long trim;
    PointPx vertex;
  };
  std::vector<Corner> corners;
  for (long i = lo; i < hi; ++i) {
    if (turn[static_cast<std::size_t>(i)] < min_turn) continue;
    bool peak = true;
    for (long j = i - k; j <= i + k && peak; ++j) {
      const long jj = closed ? (j % n + n) % n : std::clamp(j, 0L, n - 1);
      if (turn[static_cast<std::size_t>(jj)] > turn[static_cast<std::size_t>(i)] || (turn[static_cast<std::size_t>(jj)] == turn[static_cast<std::size_t>(i)] && jj < i)) peak = false;
    }
    if (!peak) continue;
    const long trim = std::clamp(std::lround(std::max(t.trim_px, t.rounding_px / std::tan(0.5 * turn[static_cast<std::size_t>(i)]))), k, 3 * k);
    if (!closed && (i - trim - run < 0 || i + trim + run >= n)) continue;
    if (closed && 2 * (trim + run) + 1 > n) continue;
    const auto a = fit(points, i - trim - run, i - trim - 1), b = fit(points, i + trim + 1, i + trim + run);
    if (!a || !b || a->rms > t.straight_rms_px || b->rms > t.straight_rms_px) continue;
    const double det = a->dx * b->dy - a->dy * b->dx;
    if (std::abs(det) < std::sin(min_turn)) continue;
    const double s = ((b->cx - a->cx) * b->dy - (b->cy - a->cy) * b->dx) / det;
    const PointPx v{a->cx + s * a->dx, a->cy + s * a->dy};
    double nearest = 1e300;
    for (long j = i - trim; j <= i + trim; ++j) nearest = std::min(nearest, distance_px(at(j), v));
    if (nearest > t.max_shift_px) continue;
    corners.push_back({i, trim, v});
  }
  if (corners.empty()) return 0;
  // Rebuild: the points within its trim of each corner give way to its vertex.
  std::vector<int> owner(static_cast<std::size_t>(n), -1);
  for (std::size_t c = 0; c < corners.size(); ++c)
    for (long j = corners[c].centre - corners[c].trim; j <= corners[c].centre + corners[c].trim; ++j) owner[static_cast<std::size_t>((j % n + n) % n)] = static_cast<int>(c);
  std::vector<PointPx> out_points;
  std::vector<double> out_widths;
  // A loop starts outside every corner so that no corner is split across the seam.
  long start = 0;
  if (closed)
    while (start < n && owner[static_cast<std::size_t>(start)] >= 0) ++start;
  int previous = -1;
  for (long m = 0; m < n; ++m) {
    const std::size_t i = static_cast<std::size_t>((start + m) % n);
    const int c = owner[i];
    if (c < 0) {
      out_points.push_back(points[i]);
      out_widths.push_back(widths[i]);
    } else if (c != previous) {
      out_points.push_back(corners[static_cast<std::size_t>(c)].vertex);
      out_widths.push_back(widths[i]);
    }
    previous = c;
  }
  points = std::move(out_points);
  widths = std::move(out_widths);
  return static_cast<int>(corners.size());
}

}  // namespace scara::compiler::vision
