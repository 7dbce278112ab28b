// Corner rebuilding by line intersection, decided by the blurred-corner model.
//
// Contract: on a polygonal part, the blur and the iso-line refinement cut each corner by an
// amount the corner model predicts from the corner's opening and the ring's measured blur
// (corner_model.hpp: 0.76 σ at 90°, 2.6 σ at a 25° tip); the edges away from the corner are
// unbiased. So: find corner candidates with Douglas-Peucker (Douglas & Peucker 1973) on the
// refined ring; fit a total-least-squares line to each candidate edge; pair edges across
// short unfitted stretches; refit each edge with only the points beyond the model's reach of
// its corners (an acute tip disturbs its edges farther out); where both edges are straight
// and turn by at least min_turn_deg, and the radius fitted to the photo's grey levels
// (fillet_fit.hpp) does not show a fillet that a sharp corner would miss by more than keeping
// it round (or, without such a radius, the outline recedes from their intersection no more
// than halfway between a sharp corner's and a kept fillet's recession), the points between
// the two fits are replaced by the intersection, or for an acute corner by the vertex the
// refiner finds (object_rings.cpp: a blurred wedge fitted to the photo, wedge_fit.hpp); a
// fillet kept round takes its fitted arc where that errs less than its outline.
#include "compiler/vision/corner_sharpening.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <vector>

#include "compiler/vision/corner_model.hpp"

namespace scara::compiler::vision {
namespace {

double distance(PointPx a, PointPx b) { return std::hypot(a.x_px - b.x_px, a.y_px - b.y_px); }

double distance_to_line(PointPx p, PointPx a, PointPx b) {
  const double dx = b.x_px - a.x_px, dy = b.y_px - a.y_px;
  const double len = std::hypot(dx, dy);
  if (len == 0) return distance(p, a);
  return std::abs((p.x_px - a.x_px) * dy - (p.y_px - a.y_px) * dx) / len;
}

double distance_to_segment(PointPx p, PointPx a, PointPx b) {
  const double dx = b.x_px - a.x_px, dy = b.y_px - a.y_px;
  const double len2 = dx * dx + dy * dy;
  const double u = len2 > 0 ? std::clamp(((p.x_px - a.x_px) * dx + (p.y_px - a.y_px) * dy) / len2, 0.0, 1.0) : 0.0;
  return distance(p, {a.x_px + u * dx, a.y_px + u * dy});
}

// Radius of the circle through three points (infinite when they are collinear).
double circumradius(PointPx a, PointPx b, PointPx c) {
  const double area2 = std::abs((b.x_px - a.x_px) * (c.y_px - a.y_px) - (b.y_px - a.y_px) * (c.x_px - a.x_px));
  if (area2 < 1e-12) return 1e18;
  return distance(a, b) * distance(b, c) * distance(c, a) / (2 * area2);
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

// Total-least-squares line through p[used] (in ring order), directed from `from` to `to`;
// nothing if fewer than min_points points or spanning less than 2.5 px.
std::optional<EdgeLine> line_through(const std::vector<PointPx>& p, const std::vector<std::size_t>& used, PointPx from,
                                     PointPx to, std::size_t min_points = 4) {
  if (used.size() < min_points || distance(p[used.front()], p[used.back()]) < 2.5) return std::nullopt;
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

// Arc length along ring[a..b] at each of its points.
std::vector<double> arc_lengths(const std::vector<PointPx>& p, std::size_t a, std::size_t b) {
  const std::size_t n = p.size();
  const std::size_t span = (b + n - a) % n;
  std::vector<double> arc(span + 1, 0.0);
  for (std::size_t k = 1; k <= span; ++k) arc[k] = arc[k - 1] + distance(p[(a + k - 1) % n], p[(a + k) % n]);
  return arc;
}

// A corner between two edges (indices into the candidate edges).
struct Corner {
  std::size_t in = 0, out = 0;
  PointPx vertex;  // from the first, rough fits
  double reach_px = 0;
};

}  // namespace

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

namespace {

// How far from the vertex an arc of radius radius_px in a wedge of opening wedge_rad touches its
// edges.
double tangent_length_px(double radius_px, double wedge_rad) { return radius_px / std::tan(wedge_rad / 2); }

// The arc of radius radius_px tangent to both lines (which meet at corner), from the in line to
// the out line, its points about 1 px apart.
std::vector<PointPx> tangent_arc(PointPx corner, const EdgeLine& in, const EdgeLine& out, double radius_px) {
  const double turn = std::abs(turn_rad(in, out));
  const double tangent = tangent_length_px(radius_px, std::numbers::pi - turn);
  const PointPx start{corner.x_px - tangent * in.dx, corner.y_px - tangent * in.dy};
  const double side = in.dx * out.dy - in.dy * out.dx > 0 ? 1 : -1;  // the centre's side of the in line
  const PointPx centre{start.x_px - side * radius_px * in.dy, start.y_px + side * radius_px * in.dx};
  const double from_angle = std::atan2(start.y_px - centre.y_px, start.x_px - centre.x_px);
  const int steps = std::max(2, static_cast<int>(std::ceil(turn * radius_px)));
  std::vector<PointPx> arc;
  for (int k = 0; k <= steps; ++k) {
    const double a = from_angle + side * turn * k / steps;
    arc.push_back({centre.x_px + radius_px * std::cos(a), centre.y_px + radius_px * std::sin(a)});
  }
  return arc;
}

}  // namespace

RebuiltCorners sharpen_corners(RingPx& ring, const CornerSharpening& t, const VertexRefiner& refine_vertex,
                               const FilletEstimator& estimate_fillet) {
  std::vector<PointPx>& p = ring.points;
  const std::size_t n = p.size();
  if (n < 12) return {};
  // Split the closed ring at vertex 0 and the vertex farthest from it.
  std::size_t far = 0;
  double far_d = -1;
  for (std::size_t i = 0; i < n; ++i) {
    const double d = distance(p[i], p[0]);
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
  std::size_t k = corners.size();
  if (k < 3) return {};
  const double sigma = t.blur_sigma_px;
  const double min_turn = t.min_turn_deg * std::numbers::pi / 180;
  // Rough lines: every candidate edge, trimmed by 3 px at both ends (a first estimate of
  // its direction; the fine fit below leaves out what the corners disturb).
  std::vector<std::optional<EdgeLine>> rough(k);
  for (std::size_t e = 0; e < k; ++e) rough[e] = fit_edge_line(p, corners[e], corners[(e + 1) % k], 3.0);
  // Candidates between two edges on one line (noise kinks that survived the chord test), or
  // between two pieces too short to fit that together make a straight edge (a gear tooth's
  // top split at its rounded ends) go: the edge is fitted whole, and corners pair across it.
  for (bool merged = true; merged && corners.size() > 3;) {
    merged = false;
    for (std::size_t e = 0; e < corners.size() && !merged; ++e) {
      const std::size_t next = (e + 1) % corners.size();
      if (static_cast<bool>(rough[e]) != static_cast<bool>(rough[next])) continue;
      if (rough[e] && std::abs(turn_rad(*rough[e], *rough[next])) >= min_turn / 2) continue;
      const std::size_t after = (next + 1) % corners.size();
      auto whole = fit_edge_line(p, corners[e], corners[after], 3.0);
      if (!whole || whole->rms_px > t.straight_rms_px) continue;
      // Between two fitted edges, two unfitted pieces make an edge on the terms of a run of
      // pieces (below): it turns by the minimum turn from both; a line nearly along one of them
      // is their corner's rounding (a 130° reflex corner split in two: its middle 4 points in a
      // line about 13° off one edge), which the pairing then spans.
      const std::size_t before = (e + corners.size() - 1) % corners.size();
      if (!rough[e] && rough[before] && rough[after] &&
          (std::abs(turn_rad(*rough[before], *whole)) < min_turn || std::abs(turn_rad(*whole, *rough[after])) < min_turn))
        continue;
      rough[e] = whole;
      corners.erase(corners.begin() + static_cast<std::ptrdiff_t>(next));
      rough.erase(rough.begin() + static_cast<std::ptrdiff_t>(next));
      merged = true;
    }
  }
  k = corners.size();
  if (k < 3) return {};
  // A run of one or more pieces too short to fit between two fitted edges may still hold a
  // straight edge whose rounded ends took its candidates (a gear tooth's 11 px flank split by
  // noise into three): its line, fitted to the run's points beyond the corner model's reach of
  // the vertices it makes with its neighbours (found with the line, twice), stands for the run.
  {
    const auto reach_of = [&](const EdgeLine& a, const EdgeLine& b) {
      return std::max(2.0, corner_reach_px(std::numbers::pi - std::abs(turn_rad(a, b)), sigma));
    };
    for (std::size_t e = 0; e < corners.size() && corners.size() > 3; ++e) {
      const std::size_t before = (e + corners.size() - 1) % corners.size();
      if (rough[e] || !rough[before]) continue;
      std::size_t last = e;
      while (!rough[(last + 1) % corners.size()] && (last + 1) % corners.size() != before) last = (last + 1) % corners.size();
      const std::size_t after = (last + 1) % corners.size();
      if (!rough[after] || after == before) continue;
      const std::size_t a = corners[e], b = corners[after];
      // A single piece can be too short for the 3 px trim from candidates already inside the
      // roundings (a 10 px root land at 45° to the pixel grid: 9 points, 3 left): the reach
      // decides which points count, so the untrimmed fit only seeds the line.
      auto line = fit_edge_line(p, a, b, 3.0);
      if (!line) line = fit_edge_line(p, a, b, 0.0);
      for (int pass = 0; line && pass < 2; ++pass) {
        const auto v1 = intersect(*rough[before], *line), v2 = intersect(*line, *rough[after]);
        if (!v1 || !v2) {
          line.reset();
          break;
        }
        const double reach1 = reach_of(*rough[before], *line), reach2 = reach_of(*line, *rough[after]);
        std::vector<std::size_t> used;
        for (std::size_t j = 0, span = (b + n - a) % n; j <= span; ++j) {
          const std::size_t i = (a + j) % n;
          if (distance(p[i], *v1) > reach1 && distance(p[i], *v2) > reach2) used.push_back(i);
        }
        line = line_through(p, used, p[a], p[b]);
      }
      if (!line || line->rms_px > t.straight_rms_px) continue;
      if (std::abs(turn_rad(*rough[before], *line)) < min_turn || std::abs(turn_rad(*line, *rough[after])) < min_turn) continue;
      rough[e] = line;
      const std::size_t pieces = (last + corners.size() - e) % corners.size();
      for (std::size_t m = 0; m < pieces; ++m) {
        const std::size_t drop = (e + 1) % corners.size();
        corners.erase(corners.begin() + static_cast<std::ptrdiff_t>(drop));
        rough.erase(rough.begin() + static_cast<std::ptrdiff_t>(drop));
        if (drop < e) --e;
      }
    }
  }
  k = corners.size();
  if (k < 3) return {};
  // A rounded corner often yields several candidates joined by short unfitted edges:
  // pair each fitted edge with the next fitted edge if only short edges lie between them
  // (an acute tip's rounding reaches up to the model's reach at the sharpest turn). The gap's
  // length bounds it, not the number of pieces: noise split a 20° tip cut 6 px short on the
  // hard photo into five.
  const double max_gap_px = 2 * std::max(t.trim_px, corner_reach_px(std::numbers::pi - 160 * std::numbers::pi / 180, sigma));
  std::vector<Corner> found;
  for (std::size_t e = 0; e < k; ++e) {
    if (!rough[e]) continue;
    std::size_t next = (e + 1) % k;
    double gap_px = 0;
    int skipped = 0;
    while (!rough[next] && skipped < 8 && next != e) {
      gap_px += distance(p[corners[next]], p[corners[(next + 1) % k]]);
      next = (next + 1) % k;
      ++skipped;
    }
    if (!rough[next] || next == e || gap_px > max_gap_px) continue;
    const double turn = std::abs(turn_rad(*rough[e], *rough[next]));
    if (turn < min_turn) continue;
    const auto vertex = intersect(*rough[e], *rough[next]);
    if (!vertex) continue;
    const double reach = std::max(2.0, corner_reach_px(std::numbers::pi - turn, sigma));
    // Between the two fitted edges, a rounding departs from both lines only near the vertex
    // (however noise split it into candidates) and passes close to it; a real edge between
    // them (a chamfer) departs farther out. Departing: farther from both lines than 3 rms,
    // along the run of such points through the stretch's point nearest the vertex.
    const EdgeLine& before = *rough[e];
    const EdgeLine& after = *rough[next];
    const double noise_px = 3 * std::max(before.rms_px, after.rms_px);
    auto departs = [&](PointPx q) {
      auto off = [&](const EdgeLine& l) { return std::abs((q.x_px - l.cx_px) * l.dy - (q.y_px - l.cy_px) * l.dx); };
      return off(before) > noise_px && off(after) > noise_px;
    };
    const std::size_t first = corners[(e + 1) % k];
    const std::size_t span = (corners[next] + n - first) % n;
    std::size_t closest = 0;
    for (std::size_t j = 1; j <= span; ++j)
      if (distance(p[(first + j) % n], *vertex) < distance(p[(first + closest) % n], *vertex)) closest = j;
    const double nearest_px = distance(p[(first + closest) % n], *vertex);
    double departure_px = nearest_px;
    for (std::size_t j = closest; j <= span && departs(p[(first + j) % n]); ++j)
      departure_px = std::max(departure_px, distance(p[(first + j) % n], *vertex));
    for (std::size_t j = closest; j-- > 0 && departs(p[(first + j) % n]);)
      departure_px = std::max(departure_px, distance(p[(first + j) % n], *vertex));
    if (departure_px > 2 * std::max(t.trim_px, reach) || nearest_px > 3 * reach) continue;
    found.push_back({e, next, *vertex, reach});
  }
  if (found.empty()) return {};
  // Fine lines: each edge refitted with the points beyond the reach of its corners.
  std::vector<const Corner*> at_start(k, nullptr), at_end(k, nullptr);
  for (const Corner& c : found) {
    at_end[c.in] = &c;
    at_start[c.out] = &c;
  }
  std::vector<std::optional<EdgeLine>> fine(k);
  for (std::size_t e = 0; e < k; ++e) {
    if (!rough[e]) continue;
    const std::size_t a = corners[e], b = corners[(e + 1) % k];
    const std::vector<double> arc = arc_lengths(p, a, b);
    std::vector<std::size_t> used;
    for (std::size_t j = 0; j < arc.size(); ++j) {
      const std::size_t i = (a + j) % n;
      const bool clear_of_start = at_start[e] ? distance(p[i], at_start[e]->vertex) > at_start[e]->reach_px
                                              : arc[j] > t.trim_px;
      const bool clear_of_end = at_end[e] ? distance(p[i], at_end[e]->vertex) > at_end[e]->reach_px
                                          : arc.back() - arc[j] > t.trim_px;
      if (clear_of_start && clear_of_end) used.push_back(i);
    }
    // Between two corners, every point kept lies beyond the model's reach, so three suffice (a
    // 12 px root land at 45° to the pixel grid keeps 3 of its 9 points beyond 3σ of both ends).
    fine[e] = line_through(p, used, p[a], p[b], at_start[e] && at_end[e] ? 3 : 4);
    // A short edge between two wide corners can lose all but a few points to their reach (a
    // gear tooth's flank of 11 px, its corners' candidates 2 px off): its rough line stands in
    // when it has 6 points or more (fewer: a curve's chord, e.g. a piece of a 12 px fillet).
    const auto wide = [&](const Corner* c) { return !c || c->reach_px <= std::max(2.0, 3 * sigma) + 1e-9; };
    if (!fine[e] && rough[e]->count >= 6 && wide(at_start[e]) && wide(at_end[e])) fine[e] = rough[e];
    if (fine[e] && fine[e]->rms_px > t.straight_rms_px) fine[e].reset();
  }
  // For each ring index, the corner point that replaces it (if any).
  std::vector<std::vector<PointPx>> replacement(n);
  std::vector<bool> removed(n, false);
  RebuiltCorners done;
  for (const Corner& c : found) {
    if (!fine[c.in] || !fine[c.out]) continue;
    const EdgeLine& in = *fine[c.in];
    const EdgeLine& out = *fine[c.out];
    const double turn = std::abs(turn_rad(in, out));
    if (turn < min_turn) continue;
    const auto crossing = intersect(in, out);
    if (!crossing || distance(*crossing, c.vertex) > c.reach_px) continue;
    const PointPx corner = *crossing;
    // Replace the points strictly between the two fitted stretches.
    const std::size_t from = (in.last_used + 1) % n;
    const std::size_t to = out.first_used;
    const std::size_t count = (to + n - from) % n;
    if (count == 0 || count > n / 2) continue;
    // The model: how far a sharp corner of this opening recedes under this blur, against
    // how far a fillet that must stay round does.
    double nearest = 1e18, sag = 0;
    for (std::size_t j = 0; j <= count; ++j) {
      const std::size_t ia = (from + j + n - 1) % n, ib = (from + j) % n;
      if (const double d = distance_to_segment(corner, p[ia], p[ib]); d < nearest) {
        nearest = d;
        // The chord's sag below the curve through its ends and their neighbours (radius at
        // least σ: a sharp corner's blurred tip is about that round).
        const double radius = std::max({sigma, 0.5, circumradius(p[(ia + n - 1) % n], p[ia], p[ib]),
                                        circumradius(p[ia], p[ib], p[(ib + 1) % n])});
        sag = distance(p[ia], p[ib]) * distance(p[ia], p[ib]) / (8 * radius);
      }
    }
    const double wedge = std::numbers::pi - turn;
    const double sharp = sharp_corner_recession_px(wedge, sigma);
    const double fillet = fillet_recession_px(wedge, t.kept_fillet_px, sigma);
    // Allowances: the outline's own scatter (twice the edges' rms) and the sag of its chords
    // across the rounded tip (spacing² / 8 radius).
    const double scatter = 2 * std::max(in.rms_px, out.rms_px);
    // The intersection is uncertain too: each line's standard error across it at the
    // intersection moves it along the bisector by 1/(2 sin(wedge/2)) of that. Where the lines
    // pin the vertex to a quarter of the two recessions' separation, a recession within two
    // such errors of the limit is not evidence of a fillet; where they do not (a few points
    // per edge, e.g. the chords of a small circle), they are not trusted with an allowance.
    auto along = [&](const EdgeLine& l) { return (corner.x_px - l.cx_px) * l.dx + (corner.y_px - l.cy_px) * l.dy; };
    const double vertex_error = std::hypot(lateral_error_px(in, along(in)), lateral_error_px(out, along(out))) /
                                (2 * std::sin(wedge / 2));
    const double allowance = vertex_error < (fillet - sharp) / 4 ? 2 * vertex_error : 0.0;
    const double limit = (sharp + fillet) / 2 + scatter + sag + allowance;
    const double clear = std::min(distance(corner, p[in.first_used]), distance(corner, p[out.last_used]));
    // An outline within a sharp corner's recession and its allowances is rebuilt whatever the
    // pixels say: they show "fillets" right at sharp vertices that no outline shows, up to 1.6 px
    // at 80° turns and 2.7 px at 60° ones (JPEG's colour and the pixel's box against the
    // model's Gaussian).
    const bool outline_sharp = nearest <= sharp + scatter + sag + allowance;
    std::optional<FilletFit> fit;
    if (estimate_fillet && !outline_sharp) fit = estimate_fillet({corner, -in.dx, -in.dy, out.dx, out.dy, c.reach_px, clear});
    bool rebuild = outline_sharp || nearest <= limit;
    std::vector<PointPx> replaced_by;  // the fitted arc, or the sharp vertex
    if (fit) {
      // The photo's verdict: rebuilt sharp unless even the smallest radius the pixels allow (two
      // standard errors) would put the sharp corner farther from its arc, R (1/sin(β/2) - 1), than
      // keeping it round can err: as the outline, which lies inside that arc by at most its
      // recession less the arc's, or as the arc of the fitted radius tangent to both lines, by
      // half its interval (the blur's rounding of a small fillet lies well inside its arc: 0.4 px
      // at 1.5 px and 90°).
      const double grow = 1 / std::sin(wedge / 2) - 1;
      const double sharp_error = fit->radius_low_px * grow;
      const double outline_error = nearest - sharp_error;
      const double tangent = tangent_length_px(fit->radius_px, wedge);
      const bool arc_fits = fit->radius_high_px < fit->searched_to_px &&
                            tangent < std::min(distance(corner, p[in.last_used]), distance(corner, p[out.first_used]));
      const double arc_error = arc_fits ? (fit->radius_high_px - fit->radius_low_px) * grow / 2 : 1e18;
      // A radius the search does not bound from above: a fillet beyond it (a large fillet's or a
      // circle's chords) when its lower end is above 0; else the pixels cannot tell, and the
      // outline's rule stands.
      if (fit->radius_high_px < fit->searched_to_px) rebuild = sharp_error <= std::min(outline_error, arc_error);
      else if (fit->radius_low_px > 0) rebuild = false;
      if (!rebuild && arc_error < outline_error) replaced_by = tangent_arc(corner, in, out, fit->radius_px);
    }
    if (!replaced_by.empty()) {
      ++done.arcs;
    } else if (rebuild) {
      replaced_by = {corner};
      if (refine_vertex && wedge < t.refine_opening_below_deg * std::numbers::pi / 180)
        if (const auto vertex = refine_vertex({corner, -in.dx, -in.dy, out.dx, out.dy, c.reach_px, clear})) replaced_by = {*vertex};
      ++done.sharp;
    } else {
      continue;
    }
    for (std::size_t j = 0; j < count; ++j) removed[(from + j) % n] = true;
    replacement[from] = std::move(replaced_by);
  }
  if (done.sharp == 0 && done.arcs == 0) return done;
  std::vector<PointPx> out;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!replacement[i].empty()) out.insert(out.end(), replacement[i].begin(), replacement[i].end());
    else if (!removed[i]) out.push_back(p[i]);
  }
  p = std::move(out);
  return done;
}

}  // namespace scara::compiler::vision
