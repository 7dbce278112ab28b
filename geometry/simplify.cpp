// Topology-preserving simplification with CGAL Polyline_simplification_2.
//
// Contract: every ring of every shape is inserted as one closed constraint into a single
// constrained Delaunay triangulation (CGAL::Constrained_triangulation_plus_2). The
// simplification removes a vertex only while the triangulation shows the new edge crosses
// no other constraint, and only while the cost (Squared_distance_cost: the largest squared
// distance from the removed original vertices to the replacing segment) stays at or below
// tolerance². Source: CGAL 2D Polyline Simplification user manual (Dyken, Dæhlen, Sevaldrud,
// "Simultaneous curve simplification", 2009). Constraint endpoints are never removed.
#include "geometry/simplify.hpp"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Constrained_triangulation_plus_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polyline_simplification_2/simplify.h>

#include "geometry/ring_ops.hpp"

namespace scara::geometry {
namespace {

namespace PS = CGAL::Polyline_simplification_2;
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using VertexBase = PS::Vertex_base_2<Kernel>;
using FaceBase = CGAL::Constrained_triangulation_face_base_2<Kernel>;
using Tds = CGAL::Triangulation_data_structure_2<VertexBase, FaceBase>;
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<Kernel, Tds, CGAL::Exact_predicates_tag>;
using Ct = CGAL::Constrained_triangulation_plus_2<Cdt>;
using ConstraintId = Ct::Constraint_id;

ConstraintId insert_ring(Ct& ct, const RingMm& ring) {
  std::vector<Kernel::Point_2> points;
  points.reserve(ring.points.size());
  for (const PointMm& p : ring.points) points.emplace_back(p.x_mm, p.y_mm);
  return ct.insert_constraint(points.begin(), points.end(), /*close=*/true);
}

RingMm read_ring(const Ct& ct, ConstraintId id, const RingMm& original) {
  RingMm ring;
  for (auto it = ct.points_in_constraint_begin(id); it != ct.points_in_constraint_end(id); ++it)
    ring.points.push_back({it->x(), it->y()});
  // A closed constraint repeats its first point at the end.
  if (ring.points.size() > 1 && ring.points.front().x_mm == ring.points.back().x_mm &&
      ring.points.front().y_mm == ring.points.back().y_mm)
    ring.points.pop_back();
  if (ring.points.size() < 3) return original;
  return ring;
}

}  // namespace

std::vector<ShapeMm> simplify(const std::vector<ShapeMm>& shapes, double tolerance_mm) {
  std::vector<ShapeMm> result;
  result.reserve(shapes.size());
  if (!(tolerance_mm > 0)) {
    for (const ShapeMm& shape : shapes) result.push_back(oriented(shape));
    return result;
  }
  Ct ct;
  std::vector<std::vector<ConstraintId>> ids(shapes.size());
  for (std::size_t s = 0; s < shapes.size(); ++s) {
    ids[s].push_back(insert_ring(ct, shapes[s].outer));
    for (const RingMm& hole : shapes[s].holes) ids[s].push_back(insert_ring(ct, hole));
  }
  PS::simplify(ct, PS::Squared_distance_cost(), PS::Stop_above_cost_threshold(tolerance_mm * tolerance_mm));
  for (std::size_t s = 0; s < shapes.size(); ++s) {
    ShapeMm shape;
    shape.outer = read_ring(ct, ids[s][0], shapes[s].outer);
    for (std::size_t h = 0; h < shapes[s].holes.size(); ++h)
      shape.holes.push_back(read_ring(ct, ids[s][h + 1], shapes[s].holes[h]));
    result.push_back(oriented(std::move(shape)));
  }
  return result;
}

}  // namespace scara::geometry
