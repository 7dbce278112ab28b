// Where a ring's corners lie between straight edges, and the edges' lines (see corner_edges.hpp).
//
// Corner candidates by Douglas-Peucker (Douglas & Peucker 1973) on the refined ring; a
// total-least-squares line through each candidate edge, trimmed at both ends; pieces too short
// for one merged or fitted as a run; edges paired across short unfitted stretches; each edge
// refitted with only its points beyond the model's reach of its corners (an acute tip disturbs
// its edges farther out).
#include "compiler/vision/corners/corner_edges.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <optional>

#include "compiler/vision/corners/corner_model.hpp"

namespace scara::compiler::vision {
namespace {

double distance_to_line(PointPx p, PointPx a, PointPx b) {
  const double dx = b.x_px - a.x_px, dy = b.y_px - a.y_px;
  const double len = std::hypot(dx, dy);
  if (len == 0) return distance_px(p, a);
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

// A corner between two edges (indices into the candidate edges).
struct Corner {
  std::size_t in = 0, out = 0;
  PointPx rough_vertex_px;
  double reach_px = 0;
};

// A ring cut at its corner candidates: piece e runs from ring index start[e] to start[e + 1]
// (cyclically), with its line where it has one.
struct Pieces {
  std::vector<std::size_t> start;
  std::vector<std::optional<EdgeLine>> line;
};

// Corner candidates of a ring of n >= 12 points, in ring order.
std::vector<std::size_t> candidates(const std::vector<PointPx>& p, double tolerance_px) {
  const std::size_t n = p.size();
  // Split the closed ring at vertex 0 and the vertex farthest from it.
  std::size_t far = 0;
  double far_d = -1;
  for (std::size_t i = 0; i < n; ++i) {
    const double d = distance_px(p[i], p[0]);
    if (d > far_d) {
      far_d = d;
      far = i;
    }
  }
  std::vector<std::size_t> corners{0};
  douglas_peucker(p, 0, far, tolerance_px, corners);
  corners.push_back(far);
  douglas_peucker(p, far, 0, tolerance_px, corners);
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
  return corners;
}

// Candidates between two edges on one line (noise kinks that survived the chord test), or
// between two pieces too short to fit that together make a straight edge (a gear tooth's top
// split at its rounded ends) go: the edge is fitted whole, and corners pair across it.
void merge_pieces(const std::vector<PointPx>& p, Pieces& pieces, const CornerSharpening& t, double min_turn) {
  std::vector<std::size_t>& corners = pieces.start;
  std::vector<std::optional<EdgeLine>>& rough = pieces.line;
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
}

// A run of one or more pieces too short to fit between two fitted edges may still hold a
// straight edge whose rounded ends took its candidates (a gear tooth's 11 px flank split by
// noise into three): its line, fitted to the run's points beyond the corner model's reach of
// the vertices it makes with its neighbours (found with the line, twice), stands for the run.
void fit_runs(const std::vector<PointPx>& p, Pieces& pieces, const CornerSharpening& t, double min_turn) {
  const std::size_t n = p.size();
  const double sigma = t.blur_sigma_px;
  std::vector<std::size_t>& corners = pieces.start;
  std::vector<std::optional<EdgeLine>>& rough = pieces.line;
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
    // roundings (a root land at 45° to the pixel grid as one 10.6 px piece: 9 points, 3 left):
    // the reach decides which points count, so the untrimmed fit only seeds the line.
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
        if (distance_px(p[i], *v1) > reach1 && distance_px(p[i], *v2) > reach2) used.push_back(i);
      }
      line = line_through(p, used, p[a], p[b]);
    }
    if (!line || line->rms_px > t.straight_rms_px) continue;
    if (std::abs(turn_rad(*rough[before], *line)) < min_turn || std::abs(turn_rad(*line, *rough[after])) < min_turn) continue;
    rough[e] = line;
    const std::size_t joined = (last + corners.size() - e) % corners.size();
    for (std::size_t m = 0; m < joined; ++m) {
      const std::size_t drop = (e + 1) % corners.size();
      corners.erase(corners.begin() + static_cast<std::ptrdiff_t>(drop));
      rough.erase(rough.begin() + static_cast<std::ptrdiff_t>(drop));
      if (drop < e) --e;
    }
  }
}

// A rounded corner often yields several candidates joined by short unfitted edges: pair each
// fitted edge with the next fitted edge if only short edges lie between them (an acute tip's
// rounding reaches up to the model's reach at the sharpest turn). The gap's length bounds it,
// not the number of pieces: noise split a 20° tip cut 6 px short on the hard photo into five.
std::vector<Corner> pair_edges(const std::vector<PointPx>& p, const Pieces& pieces, const CornerSharpening& t,
                               double min_turn) {
  const std::size_t n = p.size(), k = pieces.start.size();
  const double sigma = t.blur_sigma_px;
  const std::vector<std::size_t>& corners = pieces.start;
  const std::vector<std::optional<EdgeLine>>& rough = pieces.line;
  const double max_gap_px = 2 * std::max(t.trim_px, corner_reach_px(std::numbers::pi - 160 * std::numbers::pi / 180, sigma));
  std::vector<Corner> found;
  for (std::size_t e = 0; e < k; ++e) {
    if (!rough[e]) continue;
    std::size_t next = (e + 1) % k;
    double gap_px = 0;
    int skipped = 0;
    while (!rough[next] && skipped < 8 && next != e) {
      gap_px += distance_px(p[corners[next]], p[corners[(next + 1) % k]]);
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
      if (distance_px(p[(first + j) % n], *vertex) < distance_px(p[(first + closest) % n], *vertex)) closest = j;
    const double nearest_px = distance_px(p[(first + closest) % n], *vertex);
    double departure_px = nearest_px;
    for (std::size_t j = closest; j <= span && departs(p[(first + j) % n]); ++j)
      departure_px = std::max(departure_px, distance_px(p[(first + j) % n], *vertex));
    for (std::size_t j = closest; j-- > 0 && departs(p[(first + j) % n]);)
      departure_px = std::max(departure_px, distance_px(p[(first + j) % n], *vertex));
    if (departure_px > 2 * std::max(t.trim_px, reach) || nearest_px > 3 * reach) continue;
    found.push_back({e, next, *vertex, reach});
  }
  return found;
}

// Fine lines: each fitted edge refitted with its points beyond the reach of its corners.
std::vector<std::optional<EdgeLine>> fine_lines(const std::vector<PointPx>& p, const Pieces& pieces,
                                                const std::vector<Corner>& found, const CornerSharpening& t) {
  const std::size_t n = p.size(), k = pieces.start.size();
  const double sigma = t.blur_sigma_px;
  const std::vector<std::size_t>& corners = pieces.start;
  const std::vector<std::optional<EdgeLine>>& rough = pieces.line;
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
      const bool clear_of_start = at_start[e] ? distance_px(p[i], at_start[e]->rough_vertex_px) > at_start[e]->reach_px
                                              : arc[j] > t.trim_px;
      const bool clear_of_end = at_end[e] ? distance_px(p[i], at_end[e]->rough_vertex_px) > at_end[e]->reach_px
                                          : arc.back() - arc[j] > t.trim_px;
      if (clear_of_start && clear_of_end) used.push_back(i);
    }
    // Between two corners, every point kept lies beyond the model's reach, so three suffice (a
    // root land of about 12 px at 45° to the pixel grid keeps 3 of its 9 points beyond 3σ of
    // both ends).
    fine[e] = line_through(p, used, p[a], p[b], at_start[e] && at_end[e] ? 3 : 4);
    // A short edge between two wide corners can lose all but a few points to their reach (a
    // gear tooth's flank of 11 px, its corners' candidates 2 px off): its rough line stands in
    // when it has 6 points or more (fewer: a curve's chord, e.g. a piece of a 12 px fillet).
    const auto wide = [&](const Corner* c) { return !c || c->reach_px <= std::max(2.0, 3 * sigma) + 1e-9; };
    if (!fine[e] && rough[e]->count >= 6 && wide(at_start[e]) && wide(at_end[e])) fine[e] = rough[e];
    if (fine[e] && fine[e]->rms_px > t.straight_rms_px) fine[e].reset();
  }
  return fine;
}

}  // namespace

std::vector<EdgeCorner> corners_between_edges(const std::vector<PointPx>& p, const CornerSharpening& t) {
  if (p.size() < 12) return {};
  Pieces pieces{candidates(p, t.dp_tolerance_px), {}};
  const std::size_t k = pieces.start.size();
  if (k < 3) return {};
  const double min_turn = t.min_turn_deg * std::numbers::pi / 180;
  // Rough lines: every candidate edge, trimmed by 3 px at both ends (a first estimate of
  // its direction; the fine fit below leaves out what the corners disturb).
  pieces.line.resize(k);
  for (std::size_t e = 0; e < k; ++e) pieces.line[e] = fit_edge_line(p, pieces.start[e], pieces.start[(e + 1) % k], 3.0);
  merge_pieces(p, pieces, t, min_turn);
  if (pieces.start.size() < 3) return {};
  fit_runs(p, pieces, t, min_turn);
  if (pieces.start.size() < 3) return {};
  const std::vector<Corner> found = pair_edges(p, pieces, t, min_turn);
  if (found.empty()) return {};
  const std::vector<std::optional<EdgeLine>> fine = fine_lines(p, pieces, found, t);
  std::vector<EdgeCorner> lined;
  for (const Corner& c : found)
    if (fine[c.in] && fine[c.out]) lined.push_back({*fine[c.in], *fine[c.out], c.rough_vertex_px, c.reach_px});
  return lined;
}

}  // namespace scara::compiler::vision
