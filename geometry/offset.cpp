// Offsets by a tool radius with CGAL's approximated Minkowski offsets.
//
// Contract (material M = outer minus holes, disc D of radius r):
//   r > 0:  M ⊕ D  = offset(outer, r)  minus  ∪ inset(hole_i, r)
//   r < 0:  M ⊖ D  = inset(outer, |r|) minus  ∪ offset(hole_i, |r|)
// CGAL::approximated_offset_2 / approximated_inset_2 return exact circle-segment polygons
// whose arcs are the round tool's true path around convex corners (Wein, "Exact and
// Efficient Construction of Planar Minkowski Sums using the Convolution Method", ESA 2006;
// CGAL 2D Minkowski Sums manual, section "Offsetting a Polygon"); the differences are exact
// General_polygon_set_2 operations. Arcs become polylines with sagitta <= arc tolerance.
// A hole whose inset is empty, an outer ring whose inset is empty, and a hole that merges
// with the outside or another hole are reported in OffsetResult::vanished.
#include "geometry/offset.hpp"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/General_polygon_set_2.h>
#include <CGAL/Gps_circle_segment_traits_2.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/approximated_offset_2.h>

#include <cmath>
#include <iterator>
#include <list>
#include <numbers>
#include <sstream>

#include "geometry/ring_ops.hpp"

namespace scara::geometry {
namespace {

using Kernel = CGAL::Exact_predicates_exact_constructions_kernel;
using Polygon = CGAL::Polygon_2<Kernel>;
using Traits = CGAL::Gps_circle_segment_traits_2<Kernel>;
using ArcPolygon = Traits::Polygon_2;
using ArcPolygonWithHoles = Traits::Polygon_with_holes_2;
using ArcSet = CGAL::General_polygon_set_2<Traits>;

Polygon to_cgal_ccw(const RingMm& ring) {
  Polygon polygon;
  for (const PointMm& p : ring.points) polygon.push_back(Kernel::Point_2(p.x_mm, p.y_mm));
  if (polygon.orientation() == CGAL::CLOCKWISE) polygon.reverse_orientation();
  return polygon;
}

PointMm to_mm(const Traits::Point_2& p) { return {CGAL::to_double(p.x()), CGAL::to_double(p.y())}; }

bool same(PointMm a, PointMm b) { return std::abs(a.x_mm - b.x_mm) < 1e-9 && std::abs(a.y_mm - b.y_mm) < 1e-9; }

// Appends the arc's points from `from` towards `to` (excluding `to`) on the circle.
void append_arc(RingMm& ring, PointMm from, PointMm to, PointMm centre, double radius, bool ccw,
                double tolerance_mm) {
  const double a0 = std::atan2(from.y_mm - centre.y_mm, from.x_mm - centre.x_mm);
  const double a1 = std::atan2(to.y_mm - centre.y_mm, to.x_mm - centre.x_mm);
  double sweep = a1 - a0;
  constexpr double kTwoPi = 2 * std::numbers::pi;
  if (ccw) {
    while (sweep <= 0) sweep += kTwoPi;
  } else {
    while (sweep >= 0) sweep -= kTwoPi;
  }
  const double max_step = 2 * std::acos(std::max(-1.0, 1 - tolerance_mm / radius));
  const int steps = std::max(1, static_cast<int>(std::ceil(std::abs(sweep) / max_step)));
  ring.points.push_back(from);
  for (int i = 1; i < steps; ++i) {
    const double a = a0 + sweep * i / steps;
    ring.points.push_back({centre.x_mm + radius * std::cos(a), centre.y_mm + radius * std::sin(a)});
  }
}

RingMm to_ring(const ArcPolygon& polygon, double tolerance_mm) {
  RingMm ring;
  PointMm previous_end{};
  bool first = true;
  for (auto it = polygon.curves_begin(); it != polygon.curves_end(); ++it) {
    PointMm from = to_mm(it->source());
    PointMm to = to_mm(it->target());
    bool reversed = false;
    if (!first && !same(from, previous_end) && same(to, previous_end)) {
      std::swap(from, to);
      reversed = true;
    }
    first = false;
    previous_end = to;
    if (it->is_linear()) {
      ring.points.push_back(from);
      continue;
    }
    const auto& circle = it->supporting_circle();
    const PointMm centre{CGAL::to_double(circle.center().x()), CGAL::to_double(circle.center().y())};
    const double radius = std::sqrt(CGAL::to_double(circle.squared_radius()));
    bool ccw = it->orientation() == CGAL::COUNTERCLOCKWISE;
    if (reversed) ccw = !ccw;
    append_arc(ring, from, to, centre, radius, ccw, tolerance_mm);
  }
  // Drop repeated vertices (arc and segment endpoints meet).
  RingMm clean;
  for (const PointMm& p : ring.points)
    if (clean.points.empty() || !same(clean.points.back(), p)) clean.points.push_back(p);
  while (clean.points.size() > 1 && same(clean.points.front(), clean.points.back())) clean.points.pop_back();
  return clean;
}

ShapeMm to_shape(const ArcPolygonWithHoles& pwh, double tolerance_mm) {
  ShapeMm shape;
  shape.outer = to_ring(pwh.outer_boundary(), tolerance_mm);
  for (auto h = pwh.holes_begin(); h != pwh.holes_end(); ++h) shape.holes.push_back(to_ring(*h, tolerance_mm));
  return oriented(std::move(shape));
}

std::string radius_text(double r) {
  std::ostringstream out;
  out << r << " mm";
  return out.str();
}

// Matches each input hole to the output hole that contains one of its vertices (a grown
// hole contains its original); reports
// holes that have none (merged with the outside) or share one (merged with another hole).
void report_hole_fates(std::size_t s, const ShapeMm& input, const std::vector<ShapeMm>& pieces,
                       OffsetResult& result,
                       const std::string& reason_outside) {
  std::vector<int> first_owner_hole;
  std::vector<std::pair<std::size_t, std::size_t>> seen;
  for (std::size_t h = 0; h < input.holes.size(); ++h) {
    if (input.holes[h].points.empty()) continue;
    const PointMm probe = input.holes[h].points.front();
    bool found = false;
    for (std::size_t p = 0; p < pieces.size() && !found; ++p)
      for (std::size_t q = 0; q < pieces[p].holes.size() && !found; ++q)
        if (contains(pieces[p].holes[q], probe)) {
          found = true;
          for (std::size_t k = 0; k < seen.size(); ++k)
            if (seen[k] == std::pair{p, q}) {
              result.vanished.push_back({s, static_cast<int>(h),
                                         "hole merged with hole " + std::to_string(first_owner_hole[k])});
              goto next_hole;
            }
          seen.push_back({p, q});
          first_owner_hole.push_back(static_cast<int>(h));
        }
    if (!found) result.vanished.push_back({s, static_cast<int>(h), reason_outside});
  next_hole:;
  }
}

void offset_outward(std::size_t s, const ShapeMm& shape, double r, double tol, OffsetResult& result) {
  ArcSet set(CGAL::approximated_offset_2(to_cgal_ccw(shape.outer), r, tol / 4));
  std::vector<bool> vanished(shape.holes.size(), false);
  for (std::size_t h = 0; h < shape.holes.size(); ++h) {
    std::list<ArcPolygon> insets;
    CGAL::approximated_inset_2(to_cgal_ccw(shape.holes[h]), r, tol / 4, std::back_inserter(insets));
    if (insets.empty()) {
      vanished[h] = true;
      result.vanished.push_back({s, static_cast<int>(h),
                                 "hole is narrower than twice the radius " + radius_text(r)});
    }
    for (const ArcPolygon& inset : insets) set.difference(inset);
  }
  std::list<ArcPolygonWithHoles> out;
  set.polygons_with_holes(std::back_inserter(out));
  std::vector<ShapeMm> pieces;
  for (const auto& pwh : out) pieces.push_back(to_shape(pwh, tol));
  // A shrinking hole cannot merge with anything: its fate is known from its inset.
  for (ShapeMm& piece : pieces) {
    result.shapes.push_back(std::move(piece));
    result.source_shape.push_back(s);
  }
}

void offset_inward(std::size_t s, const ShapeMm& shape, double d, double tol, OffsetResult& result) {
  std::list<ArcPolygon> insets;
  CGAL::approximated_inset_2(to_cgal_ccw(shape.outer), d, tol / 4, std::back_inserter(insets));
  if (insets.empty()) {
    result.vanished.push_back({s, -1, "outer ring is narrower than twice the radius " + radius_text(d)});
    for (std::size_t h = 0; h < shape.holes.size(); ++h)
      result.vanished.push_back({s, static_cast<int>(h), "its outer ring vanished"});
    return;
  }
  ArcSet set;
  for (const ArcPolygon& inset : insets) set.join(inset);
  for (const RingMm& hole : shape.holes) set.difference(CGAL::approximated_offset_2(to_cgal_ccw(hole), d, tol / 4));
  std::list<ArcPolygonWithHoles> out;
  set.polygons_with_holes(std::back_inserter(out));
  if (out.empty()) {
    result.vanished.push_back({s, -1, "nothing is left once the holes grow by " + radius_text(d)});
    return;
  }
  std::vector<ShapeMm> pieces;
  for (const auto& pwh : out) pieces.push_back(to_shape(pwh, tol));
  if (pieces.size() > 1) result.split_shapes.push_back(s);
  report_hole_fates(s, shape, pieces, result,
                    "hole merged with the outer boundary");
  for (ShapeMm& piece : pieces) {
    result.shapes.push_back(std::move(piece));
    result.source_shape.push_back(s);
  }
}

}  // namespace

OffsetResult offset(const std::vector<ShapeMm>& shapes, double radius_mm, double arc_tolerance_mm) {
  OffsetResult result;
  for (std::size_t s = 0; s < shapes.size(); ++s) {
    if (radius_mm == 0) {
      result.shapes.push_back(oriented(shapes[s]));
      result.source_shape.push_back(s);
    } else if (radius_mm > 0) {
      offset_outward(s, shapes[s], radius_mm, arc_tolerance_mm, result);
    } else {
      offset_inward(s, shapes[s], -radius_mm, arc_tolerance_mm, result);
    }
  }
  return result;
}

}  // namespace scara::geometry
