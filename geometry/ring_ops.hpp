#pragma once
// Measures and orientation of rings and shapes in mm (plain code, no CGAL).
#include <cstddef>
#include <optional>
#include <vector>

#include "geometry/polygon.hpp"

namespace scara::geometry {

//! Signed area in mm² (shoelace): positive when the ring runs counter-clockwise.
double signed_area_mm2(const RingMm& ring);

//! Area of a shape in mm²: outer area minus the holes' areas (orientation ignored).
double area_mm2(const ShapeMm& shape);

//! Perimeter of the closed ring in mm.
double perimeter_mm(const RingMm& ring);

//! The same shape with the outer ring counter-clockwise and every hole clockwise.
ShapeMm oriented(ShapeMm shape);

//! True when the outer ring is counter-clockwise and every hole clockwise.
bool is_oriented(const ShapeMm& shape);

//! A pair of edges of one ring that cross or touch (indices of their first vertices).
struct SelfIntersection {
  std::size_t edge_a = 0;  //!< edge from vertex edge_a to edge_a+1
  std::size_t edge_b = 0;  //!< edge from vertex edge_b to edge_b+1
};

//! The first pair of non-adjacent edges that intersect, or nothing for a simple ring.
//! O(n²); rings of a few thousand vertices are fine.
std::optional<SelfIntersection> find_self_intersection(const RingMm& ring);

//! True when no two edges of the two rings intersect.
bool rings_disjoint(const RingMm& a, const RingMm& b);

//! True when the point lies strictly inside the ring (even-odd rule).
bool contains(const RingMm& ring, PointMm p);

//! Distance in mm from p to the nearest edge of any ring of the shapes.
double distance_to_boundary_mm(const std::vector<ShapeMm>& shapes, PointMm p);

//! Points along every ring of the shapes, at most step_mm apart, vertices included.
std::vector<PointMm> sample_boundary(const std::vector<ShapeMm>& shapes, double step_mm);

//! Distances from one set of outlines to another, for accuracy measurements.
struct BoundaryDistance {
  double rms_mm = 0;     //!< root mean square of the sampled distances
  double max_mm = 0;     //!< largest sampled distance
  std::size_t samples = 0;  //!< number of sampled points
};

//! Distance from points sampled every step_mm along `from` to the boundary of `to`.
BoundaryDistance boundary_distance(const std::vector<ShapeMm>& from,
                                   const std::vector<ShapeMm>& to, double step_mm);

}  // namespace scara::geometry
