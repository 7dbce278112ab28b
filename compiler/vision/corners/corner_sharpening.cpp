// Corner rebuilding by line intersection, decided by the blurred-corner model.
//
// Contract: on a polygonal part, the blur and the iso-line refinement cut each corner by an
// amount the corner model predicts from the corner's opening and the ring's measured blur
// (corner_model.hpp: 0.76 σ at 90°, 2.6 σ at a 25° tip); the edges away from the corner are
// unbiased. So: find the corners between straight edges and their edges' lines, fitted beyond
// the model's reach (corner_edges.hpp); where the lines turn by at least min_turn_deg and the
// radius fitted to the photo's grey levels (fillet_fit.hpp) may be 0 (or, for an acute corner or
// without such a radius, the outline recedes from their intersection no more than halfway
// between a sharp corner's and a kept fillet's recession), the points between the two fits are
// replaced by the intersection, or for an acute corner by the vertex the refiner finds
// (object_rings.cpp: a blurred wedge fitted to the photo, wedge_fit.hpp); a corner the photo
// shows round takes the arc of the smallest radius the pixels allow, tangent to both lines,
// where its tangent points lie within the points replaced, and else keeps its outline.
#include "compiler/vision/corners/corner_sharpening.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <vector>

#include "compiler/vision/corners/corner_edges.hpp"
#include "compiler/vision/corners/corner_model.hpp"
#include "compiler/vision/shared/parallel_work.hpp"

namespace scara::compiler::vision {
namespace {

double distance_to_segment(PointPx p, PointPx a, PointPx b) {
  const double dx = b.x_px - a.x_px, dy = b.y_px - a.y_px;
  const double len2 = dx * dx + dy * dy;
  const double u = len2 > 0 ? std::clamp(((p.x_px - a.x_px) * dx + (p.y_px - a.y_px) * dy) / len2, 0.0, 1.0) : 0.0;
  return distance_px(p, {a.x_px + u * dx, a.y_px + u * dy});
}

// Radius of the circle through three points (infinite when they are collinear).
double circumradius(PointPx a, PointPx b, PointPx c) {
  const double area2 = std::abs((b.x_px - a.x_px) * (c.y_px - a.y_px) - (b.y_px - a.y_px) * (c.x_px - a.x_px));
  if (area2 < 1e-12) return 1e18;
  return distance_px(a, b) * distance_px(b, c) * distance_px(c, a) / (2 * area2);
}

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

// One corner's rebuilding: the ring's points from..from + count - 1 replaced by an arc or a
// vertex, or nothing when the corner stays as it is.
struct Rebuilt {
  std::size_t from = 0, count = 0;
  std::vector<PointPx> replaced_by;
  bool arc = false;
};

std::optional<Rebuilt> rebuilt_corner(const EdgeCorner& c, const std::vector<PointPx>& p, const CornerSharpening& t,
                                      const VertexRefiner& refine_vertex, const FilletEstimator& estimate_fillet) {
  const std::size_t n = p.size();
  const double sigma = t.blur_sigma_px;
  const double min_turn = t.min_turn_deg * std::numbers::pi / 180;
  const EdgeLine& in = c.in;
  const EdgeLine& out = c.out;
  const double turn = std::abs(turn_rad(in, out));
  if (turn < min_turn) return std::nullopt;
  const auto crossing = intersect(in, out);
  if (!crossing || distance_px(*crossing, c.rough_vertex_px) > c.reach_px) return std::nullopt;
  const PointPx corner = *crossing;
  // Replace the points strictly between the two fitted stretches.
  const std::size_t from = (in.last_used + 1) % n;
  const std::size_t to = out.first_used;
  const std::size_t count = (to + n - from) % n;
  if (count == 0 || count > n / 2) return std::nullopt;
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
      sag = distance_px(p[ia], p[ib]) * distance_px(p[ia], p[ib]) / (8 * radius);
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
  const double clear = std::min(distance_px(corner, p[in.first_used]), distance_px(corner, p[out.last_used]));
  // Acute corners take their vertex from the wedge fit, and no radius: seeded at the lines'
  // intersection, whose error the opening multiplies by 1/(2 sin(β/2)), the fit shows caps at
  // their tips even on noise-free photos (see the vision README), and a fillet of radius R lies
  // R (1/sin(β/2) - 1) from the vertex, 3.4 R at 26°.
  const bool acute = wedge < t.refine_opening_below_deg * std::numbers::pi / 180;
  std::optional<FilletFit> fit;
  if (estimate_fillet && !acute) fit = estimate_fillet({corner, -in.dx, -in.dy, out.dx, out.dy, c.reach_px, clear});
  bool rebuild = nearest <= limit;
  std::vector<PointPx> replaced_by;  // R_lo's arc, or the sharp vertex
  if (fit) {
    // The photo's verdict. Its interval's lower end (three standard errors) is the smallest
    // radius the pixels allow: where it is 0 the corner is rebuilt sharp; else it is kept
    // round and no rounder than that, as that radius's arc tangent to both lines, where its
    // tangent points lie within the points replaced, else as its outline. The outline lies
    // inside the arc (the blur's rounding of a small fillet: 0.4 px at 1.5 px and 90°), and a
    // sharp corner the pixels take for round errs by its whole recession kept as its outline
    // (the 60° star's hard photo, seed 15: 0.35 mm), by R_lo (1/sin(β/2) - 1) as the arc. A
    // radius the search does not bound from above is a fillet beyond it (a large fillet's or a
    // circle's chords) when its lower end is above 0; else the pixels cannot tell, and the
    // outline's rule stands.
    const double low = fit->radius_low_px;
    const bool bounded = fit->radius_high_px < fit->searched_to_px;
    if (bounded || low > 0) rebuild = low <= 0;
    if (!rebuild && bounded &&
        tangent_length_px(low, wedge) < std::min(distance_px(corner, p[in.last_used]), distance_px(corner, p[out.first_used])))
      replaced_by = tangent_arc(corner, in, out, low);
  }
  const bool arc = !replaced_by.empty();
  if (!arc && !rebuild) return std::nullopt;
  if (!arc) {
    replaced_by = {corner};
    if (refine_vertex && acute)
      if (const auto vertex = refine_vertex({corner, -in.dx, -in.dy, out.dx, out.dy, c.reach_px, clear})) replaced_by = {*vertex};
  }
  return Rebuilt{from, count, std::move(replaced_by), arc};
}

}  // namespace

RebuiltCorners sharpen_corners(RingPx& ring, const CornerSharpening& t, const VertexRefiner& refine_vertex,
                               const FilletEstimator& estimate_fillet) {
  std::vector<PointPx>& p = ring.points;
  const std::size_t n = p.size();
  const std::vector<EdgeCorner> found = corners_between_edges(p, t);
  if (found.empty()) return {};
  // Each corner is judged on the ring as refined (the fits at once, each on its own), then
  // applied in the corners' order.
  std::vector<std::optional<Rebuilt>> rebuilt(found.size());
  for_each_index(found.size(), [&](std::size_t i) { rebuilt[i] = rebuilt_corner(found[i], p, t, refine_vertex, estimate_fillet); });
  // For each ring index, the corner point that replaces it (if any).
  std::vector<std::vector<PointPx>> replacement(n);
  std::vector<bool> removed(n, false);
  RebuiltCorners done;
  for (std::optional<Rebuilt>& r : rebuilt) {
    if (!r) continue;
    ++(r->arc ? done.arcs : done.sharp);
    for (std::size_t j = 0; j < r->count; ++j) removed[(r->from + j) % n] = true;
    replacement[r->from] = std::move(r->replaced_by);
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
