// Corner rebuilding by line intersection.
//
// Contract: on a polygonal part, the blur and the iso-line refinement cut each corner by
// about 0.77 σ (90°) and more for acute corners; the edges away from the corner are
// unbiased. So: find corner candidates with Douglas-Peucker (Douglas & Peucker 1973) on
// the refined ring; fit a total-least-squares line to each candidate edge's points more
// than trim_px from both ends; where both edges at a candidate are straight (rms below
// straight_rms_px) and turn by at least min_turn_deg, the points within the trimmed ends
// are replaced by the two lines' intersection.
#include "compiler/vision/corner_sharpening.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <vector>

namespace scara::compiler::vision {
namespace {

double distance_to_line(PointPx p, PointPx a, PointPx b) {
  const double dx = b.x_px - a.x_px, dy = b.y_px - a.y_px;
  const double len = std::hypot(dx, dy);
  if (len == 0) return std::hypot(p.x_px - a.x_px, p.y_px - a.y_px);
  return std::abs((p.x_px - a.x_px) * dy - (p.y_px - a.y_px) * dx) / len;
}

// Douglas-Peucker on the open chain ring[first..last] (indices modulo n), appending kept
// interior indices in order.
void douglas_peucker(const std::vector<PointPx>& p, std::size_t first, std::size_t last, double tolerance,
                     std::vector<std::size_t>& kept) {
  const std::size_t n = p.size();
  const std::size_t span = (last + n - first) % n;
  if (span < 2) return;
  double worst = -1;
  std::size_t worst_index = first;
  for (std::size_t k = 1; k < span; ++k) {
    const std::size_t i = (first + k) % n;
    const double d = distance_to_line(p[i], p[first], p[last]);
    if (d > worst) {
      worst = d;
      worst_index = i;
    }
  }
  if (worst <= tolerance) return;
  douglas_peucker(p, first, worst_index, tolerance, kept);
  kept.push_back(worst_index);
  douglas_peucker(p, worst_index, last, tolerance, kept);
}

}  // namespace

std::optional<EdgeLine> fit_edge_line(const std::vector<PointPx>& p, std::size_t a, std::size_t b, double trim) {
  const std::size_t n = p.size();
  const std::size_t span = (b + n - a) % n;
  std::vector<double> arc(span + 1, 0.0);
  for (std::size_t k = 1; k <= span; ++k) {
    const PointPx& u = p[(a + k - 1) % n];
    const PointPx& v = p[(a + k) % n];
    arc[k] = arc[k - 1] + std::hypot(v.x_px - u.x_px, v.y_px - u.y_px);
  }
  const double length = arc[span];
  std::vector<std::size_t> used;
  for (std::size_t k = 0; k <= span; ++k)
    if (arc[k] > trim && length - arc[k] > trim) used.push_back((a + k) % n);
  if (used.size() < 5 || length - 2 * trim < 4) return std::nullopt;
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
  // Direction along the ring.
  const PointPx& s = p[a];
  const PointPx& e = p[b];
  if ((e.x_px - s.x_px) * line.dx + (e.y_px - s.y_px) * line.dy < 0) {
    line.dx = -line.dx;
    line.dy = -line.dy;
  }
  double sum2 = 0;
  for (std::size_t i : used) {
    const double d = (p[i].x_px - mx) * line.dy - (p[i].y_px - my) * line.dx;
    sum2 += d * d;
  }
  line.rms_px = std::sqrt(sum2 / static_cast<double>(used.size()));
  return line;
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

int sharpen_corners(RingPx& ring, const CornerSharpening& t) {
  std::vector<PointPx>& p = ring.points;
  const std::size_t n = p.size();
  if (n < 12) return 0;
  // Split the closed ring at vertex 0 and the vertex farthest from it.
  std::size_t far = 0;
  double far_d = -1;
  for (std::size_t i = 0; i < n; ++i) {
    const double d = std::hypot(p[i].x_px - p[0].x_px, p[i].y_px - p[0].y_px);
    if (d > far_d) {
      far_d = d;
      far = i;
    }
  }
  std::vector<std::size_t> corners{0};
  douglas_peucker(p, 0, far, t.dp_tolerance_px, corners);
  corners.push_back(far);
  douglas_peucker(p, far, 0, t.dp_tolerance_px, corners);
  // Drop candidates where the chords hardly turn (a kink from noise splitting an edge).
  for (bool changed = true; changed && corners.size() > 3;) {
    changed = false;
    for (std::size_t c = 0; c < corners.size(); ++c) {
      const PointPx& a = p[corners[(c + corners.size() - 1) % corners.size()]];
      const PointPx& b = p[corners[c]];
      const PointPx& d = p[corners[(c + 1) % corners.size()]];
      const double turn = std::atan2((b.x_px - a.x_px) * (d.y_px - b.y_px) - (b.y_px - a.y_px) * (d.x_px - b.x_px),
                                     (b.x_px - a.x_px) * (d.x_px - b.x_px) + (b.y_px - a.y_px) * (d.y_px - b.y_px));
      if (std::abs(turn) < 8 * std::numbers::pi / 180) {
        corners.erase(corners.begin() + static_cast<std::ptrdiff_t>(c));
        changed = true;
        break;
      }
    }
  }
  const std::size_t k = corners.size();
  if (k < 3) return 0;
  std::vector<std::optional<EdgeLine>> edges(k);
  for (std::size_t e = 0; e < k; ++e) {
    edges[e] = fit_edge_line(p, corners[e], corners[(e + 1) % k], t.trim_px);
    if (edges[e] && edges[e]->rms_px > t.straight_rms_px) edges[e].reset();
  }
  const double min_turn = t.min_turn_deg * std::numbers::pi / 180;
  // For each ring index, the corner point that replaces it (if any).
  std::vector<std::optional<PointPx>> replacement(n);
  std::vector<bool> removed(n, false);
  int rebuilt = 0;
  // A rounded corner often yields two or three candidates joined by short unfitted edges:
  // pair each fitted edge with the next fitted edge if only short edges lie between them.
  for (std::size_t e = 0; e < k; ++e) {
    if (!edges[e]) continue;
    std::size_t next = (e + 1) % k;
    double gap_px = 0;
    int skipped = 0;
    while (!edges[next] && skipped < 3) {
      const PointPx& a = p[corners[next]];
      const PointPx& b = p[corners[(next + 1) % k]];
      gap_px += std::hypot(b.x_px - a.x_px, b.y_px - a.y_px);
      next = (next + 1) % k;
      ++skipped;
    }
    if (!edges[next] || next == e || gap_px > 2 * t.trim_px) continue;
    const EdgeLine& in = *edges[e];
    const EdgeLine& out = *edges[next];
    if (std::abs(turn_rad(in, out)) < min_turn) continue;
    const auto crossing = intersect(in, out);
    if (!crossing) continue;
    const PointPx corner = *crossing;
    const PointPx& candidate = p[corners[(e + 1) % k]];
    if (std::hypot(corner.x_px - candidate.x_px, corner.y_px - candidate.y_px) > 3 * t.trim_px) continue;
    // Replace the points strictly between the two fitted stretches.
    const std::size_t from = (in.last_used + 1) % n;
    const std::size_t to = out.first_used;
    const std::size_t count = (to + n - from) % n;
    if (count == 0 || count > n / 2) continue;
    // A real fillet keeps the outline far from the would-be vertex.
    double nearest = 1e18;
    for (std::size_t j = 0; j < count; ++j) {
      const PointPx& q = p[(from + j) % n];
      nearest = std::min(nearest, std::hypot(q.x_px - corner.x_px, q.y_px - corner.y_px));
    }
    const double interior = std::numbers::pi - std::abs(turn_rad(in, out));
    if (nearest > t.max_rounding_px / std::sin(interior / 2)) continue;
    for (std::size_t j = 0; j < count; ++j) removed[(from + j) % n] = true;
    replacement[from] = corner;
    ++rebuilt;
  }
  if (rebuilt == 0) return 0;
  std::vector<PointPx> out;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (replacement[i]) out.push_back(*replacement[i]);
    else if (!removed[i]) out.push_back(p[i]);
  }
  p = std::move(out);
  return rebuilt;
}

}  // namespace scara::compiler::vision
