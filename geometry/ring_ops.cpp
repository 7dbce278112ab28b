#include "geometry/ring_ops.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace scara::geometry {
namespace {

double cross(PointMm o, PointMm a, PointMm b) {
  return (a.x_mm - o.x_mm) * (b.y_mm - o.y_mm) - (a.y_mm - o.y_mm) * (b.x_mm - o.x_mm);
}

bool on_segment(PointMm a, PointMm b, PointMm p) {
  return std::min(a.x_mm, b.x_mm) <= p.x_mm && p.x_mm <= std::max(a.x_mm, b.x_mm) &&
         std::min(a.y_mm, b.y_mm) <= p.y_mm && p.y_mm <= std::max(a.y_mm, b.y_mm);
}

int sign(double v) { return (v > 0) - (v < 0); }

// Closed segments ab and cd share a point (orientation tests, collinear cases included).
bool segments_intersect(PointMm a, PointMm b, PointMm c, PointMm d) {
  const int d1 = sign(cross(c, d, a));
  const int d2 = sign(cross(c, d, b));
  const int d3 = sign(cross(a, b, c));
  const int d4 = sign(cross(a, b, d));
  if (d1 * d2 < 0 && d3 * d4 < 0) return true;
  if (d1 == 0 && on_segment(c, d, a)) return true;
  if (d2 == 0 && on_segment(c, d, b)) return true;
  if (d3 == 0 && on_segment(a, b, c)) return true;
  if (d4 == 0 && on_segment(a, b, d)) return true;
  return false;
}

double distance_to_segment(PointMm p, PointMm a, PointMm b) {
  const double dx = b.x_mm - a.x_mm;
  const double dy = b.y_mm - a.y_mm;
  const double len2 = dx * dx + dy * dy;
  double t = len2 > 0 ? ((p.x_mm - a.x_mm) * dx + (p.y_mm - a.y_mm) * dy) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(p.x_mm - (a.x_mm + t * dx), p.y_mm - (a.y_mm + t * dy));
}

void reverse_ring(RingMm& ring) { std::reverse(ring.points.begin(), ring.points.end()); }

template <class F>
void for_each_ring(const std::vector<ShapeMm>& shapes, F&& f) {
  for (const ShapeMm& shape : shapes) {
    f(shape.outer);
    for (const RingMm& hole : shape.holes) f(hole);
  }
}

}  // namespace

double signed_area_mm2(const RingMm& ring) {
  const auto& p = ring.points;
  double twice = 0;
  for (std::size_t i = 0, n = p.size(); i < n; ++i) {
    const PointMm& a = p[i];
    const PointMm& b = p[(i + 1) % n];
    twice += a.x_mm * b.y_mm - b.x_mm * a.y_mm;
  }
  return twice / 2;
}

double area_mm2(const ShapeMm& shape) {
  double area = std::abs(signed_area_mm2(shape.outer));
  for (const RingMm& hole : shape.holes) area -= std::abs(signed_area_mm2(hole));
  return area;
}

double perimeter_mm(const RingMm& ring) {
  double length = 0;
  const auto& p = ring.points;
  for (std::size_t i = 0, n = p.size(); i < n; ++i) {
    const PointMm& a = p[i];
    const PointMm& b = p[(i + 1) % n];
    length += std::hypot(b.x_mm - a.x_mm, b.y_mm - a.y_mm);
  }
  return length;
}

ShapeMm oriented(ShapeMm shape) {
  if (signed_area_mm2(shape.outer) < 0) reverse_ring(shape.outer);
  for (RingMm& hole : shape.holes)
    if (signed_area_mm2(hole) > 0) reverse_ring(hole);
  return shape;
}

bool is_oriented(const ShapeMm& shape) {
  if (signed_area_mm2(shape.outer) <= 0) return false;
  return std::all_of(shape.holes.begin(), shape.holes.end(),
                     [](const RingMm& hole) { return signed_area_mm2(hole) < 0; });
}

std::optional<SelfIntersection> find_self_intersection(const RingMm& ring) {
  const auto& p = ring.points;
  const std::size_t n = p.size();
  if (n < 3) return SelfIntersection{0, 0};
  for (std::size_t i = 0; i < n; ++i) {
    const PointMm a = p[i];
    const PointMm b = p[(i + 1) % n];
    const double minx = std::min(a.x_mm, b.x_mm), maxx = std::max(a.x_mm, b.x_mm);
    const double miny = std::min(a.y_mm, b.y_mm), maxy = std::max(a.y_mm, b.y_mm);
    for (std::size_t j = i + 1; j < n; ++j) {
      const bool adjacent = j == i + 1 || (i == 0 && j == n - 1);
      const PointMm c = p[j];
      const PointMm d = p[(j + 1) % n];
      if (std::max(c.x_mm, d.x_mm) < minx || std::min(c.x_mm, d.x_mm) > maxx ||
          std::max(c.y_mm, d.y_mm) < miny || std::min(c.y_mm, d.y_mm) > maxy)
        continue;
      if (adjacent) {
        // Adjacent edges share one vertex; they intersect only if they fold back on each other.
        const PointMm shared = j == i + 1 ? b : a;
        const PointMm other_a = j == i + 1 ? a : b;
        const PointMm other_b = j == i + 1 ? d : c;
        if (cross(shared, other_a, other_b) == 0 &&
            (other_a.x_mm - shared.x_mm) * (other_b.x_mm - shared.x_mm) +
                    (other_a.y_mm - shared.y_mm) * (other_b.y_mm - shared.y_mm) > 0)
          return SelfIntersection{i, j};
        continue;
      }
      if (segments_intersect(a, b, c, d)) return SelfIntersection{i, j};
    }
  }
  return std::nullopt;
}

bool rings_disjoint(const RingMm& ra, const RingMm& rb) {
  const auto& p = ra.points;
  const auto& q = rb.points;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = 0; j < q.size(); ++j)
      if (segments_intersect(p[i], p[(i + 1) % p.size()], q[j], q[(j + 1) % q.size()]))
        return false;
  return true;
}

bool contains(const RingMm& ring, PointMm pt) {
  bool inside = false;
  const auto& p = ring.points;
  for (std::size_t i = 0, n = p.size(), j = n - 1; i < n; j = i++) {
    if ((p[i].y_mm > pt.y_mm) != (p[j].y_mm > pt.y_mm)) {
      const double x = p[j].x_mm + (pt.y_mm - p[j].y_mm) * (p[i].x_mm - p[j].x_mm) /
                                       (p[i].y_mm - p[j].y_mm);
      if (pt.x_mm < x) inside = !inside;
    }
  }
  return inside;
}

double distance_to_boundary_mm(const std::vector<ShapeMm>& shapes, PointMm pt) {
  double best = std::numeric_limits<double>::infinity();
  for_each_ring(shapes, [&](const RingMm& ring) {
    const auto& p = ring.points;
    for (std::size_t i = 0, n = p.size(); i < n; ++i)
      best = std::min(best, distance_to_segment(pt, p[i], p[(i + 1) % n]));
  });
  return best;
}

std::vector<PointMm> sample_boundary(const std::vector<ShapeMm>& shapes, double step_mm) {
  std::vector<PointMm> out;
  for_each_ring(shapes, [&](const RingMm& ring) {
    const auto& p = ring.points;
    for (std::size_t i = 0, n = p.size(); i < n; ++i) {
      const PointMm a = p[i];
      const PointMm b = p[(i + 1) % n];
      const double length = std::hypot(b.x_mm - a.x_mm, b.y_mm - a.y_mm);
      const int steps = std::max(1, static_cast<int>(std::ceil(length / step_mm)));
      for (int s = 0; s < steps; ++s) {
        const double t = static_cast<double>(s) / steps;
        out.push_back({a.x_mm + t * (b.x_mm - a.x_mm), a.y_mm + t * (b.y_mm - a.y_mm)});
      }
    }
  });
  return out;
}

BoundaryDistance boundary_distance(const std::vector<ShapeMm>& from, const std::vector<ShapeMm>& to,
                                   double step_mm) {
  BoundaryDistance result;
  double sum2 = 0;
  for (const PointMm& p : sample_boundary(from, step_mm)) {
    const double d = distance_to_boundary_mm(to, p);
    sum2 += d * d;
    result.max_mm = std::max(result.max_mm, d);
    ++result.samples;
  }
  if (result.samples > 0) result.rms_mm = std::sqrt(sum2 / static_cast<double>(result.samples));
  return result;
}

}  // namespace scara::geometry
