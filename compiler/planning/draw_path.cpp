#include "compiler/planning/draw_path.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace scara::compiler {

using geometry::PointMm;

PointMm PathPiece::at(double s) const {
  if (kind == Kind::line) return {start.x_mm + dir_x * s, start.y_mm + dir_y * s};
  const double a = angle0_rad + turn * s / radius_mm;
  return {start.x_mm + radius_mm * std::cos(a), start.y_mm + radius_mm * std::sin(a)};
}

namespace {

// A corner turning less than this is straight on, rad.
constexpr double kStraightTurnRad = 1e-9;
// A trimmed edge shorter than this is left out, mm.
constexpr double kShortestPieceMm = 1e-12;

PathPiece line(PointMm a, PointMm b, int vertex) {
  PathPiece p;
  p.start = a;
  p.length_mm = std::hypot(b.x_mm - a.x_mm, b.y_mm - a.y_mm);
  if (p.length_mm > 0) p.dir_x = (b.x_mm - a.x_mm) / p.length_mm, p.dir_y = (b.y_mm - a.y_mm) / p.length_mm;
  p.vertex = vertex;
  return p;
}

struct Corner {
  enum class Kind { straight, arc, stop };
  Kind kind = Kind::stop;
  double tangent_mm = 0;  // distance from the vertex to each tangent point (arc only)
  PathPiece arc;
};

// The blend arc at vertex v between edges (prev -> v) and (v -> next).
Corner blend_corner(PointMm prev, PointMm v, PointMm next, double tol_mm, int vertex) {
  Corner c;
  const double l_in = std::hypot(v.x_mm - prev.x_mm, v.y_mm - prev.y_mm);
  const double l_out = std::hypot(next.x_mm - v.x_mm, next.y_mm - v.y_mm);
  if (!(l_in > 0) || !(l_out > 0)) return c;
  const double ix = (v.x_mm - prev.x_mm) / l_in, iy = (v.y_mm - prev.y_mm) / l_in;
  const double ox = (next.x_mm - v.x_mm) / l_out, oy = (next.y_mm - v.y_mm) / l_out;
  const double cross = ix * oy - iy * ox, dot = ix * ox + iy * oy;
  const double turn = std::atan2(std::abs(cross), dot);  // 0 straight on, pi reversal
  if (turn < kStraightTurnRad) {
    c.kind = Corner::Kind::straight;
    return c;
  }
  if (turn > kMaxBlendTurnRad) return c;
  const double half_tan = std::tan(turn / 2);
  // Distance from the vertex to the arc's midpoint: R (1 / cos(turn/2) - 1).
  const double r_tol = tol_mm / (1.0 / std::cos(turn / 2) - 1.0);
  const double t = std::min({r_tol * half_tan, 0.5 * l_in, 0.5 * l_out});
  const double r = t / half_tan;
  if (r < kMinBlendRadiusMm) return c;  // a stop
  const double side = cross > 0 ? 1.0 : -1.0;  // centre to the left for a left turn
  const PointMm t_in{v.x_mm - ix * t, v.y_mm - iy * t};
  const PointMm centre{t_in.x_mm - side * iy * r, t_in.y_mm + side * ix * r};
  c.kind = Corner::Kind::arc;
  c.tangent_mm = t;
  c.arc.kind = PathPiece::Kind::arc;
  c.arc.start = centre;
  c.arc.radius_mm = r;
  c.arc.angle0_rad = std::atan2(t_in.y_mm - centre.y_mm, t_in.x_mm - centre.x_mm);
  c.arc.turn = side;
  c.arc.length_mm = r * turn;
  c.arc.vertex = vertex;
  return c;
}

}  // namespace

std::vector<PathRun> draw_runs(const std::vector<PointMm>& pts, bool blend, double blend_tol_mm, bool open) {
  const std::size_t n = pts.size();
  std::vector<PathRun> runs;
  if (n < 2) return runs;
  const std::size_t edges = open ? n - 1 : n;  // an open path has no edge back to its start
  if (!blend) {
    for (std::size_t i = 0; i < edges; ++i) {
      PathPiece p = line(pts[i], pts[(i + 1) % n], static_cast<int>(i));
      if (p.length_mm > 0) runs.push_back({p});
    }
    return runs;
  }
  // Corner k at vertex k (k = 1..n-1, or 1..n-2 on an open path); the seam (vertex 0) and the
  // end of an open path are stops.
  std::vector<Corner> corners(n);
  for (std::size_t k = 1; k < (open ? n - 1 : n); ++k)
    corners[k] = blend_corner(pts[k - 1], pts[k], pts[(k + 1) % n], blend_tol_mm, static_cast<int>(k));
  PathRun run;
  auto flush = [&] {
    if (!run.empty()) runs.push_back(run);
    run.clear();
  };
  for (std::size_t i = 0; i < edges; ++i) {
    const PointMm a = pts[i], b = pts[(i + 1) % n];
    const std::size_t next = (i + 1) % n;
    const bool last = i + 1 == edges;
    const double t_start = corners[i].tangent_mm;
    const double t_end = last ? 0.0 : corners[next].tangent_mm;
    PathPiece edge = line(a, b, static_cast<int>(i));
    if (!(edge.length_mm > 0)) continue;
    PathPiece trimmed = edge;
    trimmed.start = {a.x_mm + edge.dir_x * t_start, a.y_mm + edge.dir_y * t_start};
    trimmed.length_mm = edge.length_mm - t_start - t_end;
    if (trimmed.length_mm > kShortestPieceMm) run.push_back(trimmed);
    if (last) break;
    if (corners[next].kind == Corner::Kind::arc) run.push_back(corners[next].arc);
    if (corners[next].kind == Corner::Kind::stop) flush();
  }
  flush();
  return runs;
}

double distance_to_segment_mm(PointMm a, PointMm b, PointMm p) {
  const double ex = b.x_mm - a.x_mm, ey = b.y_mm - a.y_mm;
  const double len_sq = ex * ex + ey * ey;
  double t = len_sq > 0 ? ((p.x_mm - a.x_mm) * ex + (p.y_mm - a.y_mm) * ey) / len_sq : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(p.x_mm - a.x_mm - t * ex, p.y_mm - a.y_mm - t * ey);
}

double distance_to_ring_mm(std::span<const PointMm> pts, PointMm p) {
  const std::size_t n = pts.size();
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) best = std::min(best, distance_to_segment_mm(pts[i], pts[(i + 1) % n], p));
  return best;
}

double distance_to_open_path_mm(const std::vector<PointMm>& pts, PointMm p) {
  if (pts.size() < 2) return pts.empty() ? std::numeric_limits<double>::infinity() : std::hypot(p.x_mm - pts[0].x_mm, p.y_mm - pts[0].y_mm);
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < pts.size(); ++i)
    best = std::min(best, distance_to_ring_mm(std::array<PointMm, 2>{pts[i], pts[i + 1]}, p));
  return best;
}

}  // namespace scara::compiler
