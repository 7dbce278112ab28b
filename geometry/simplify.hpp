#pragma once
// Topology-preserving simplification of outlines in mm (CGAL Polyline_simplification_2).
#include <vector>

#include "geometry/polygon.hpp"

namespace scara::geometry {

//! Default simplification tolerance in mm: well under the 0.1 mm accuracy goal.
inline constexpr double kDefaultSimplifyToleranceMm = 0.05;

//! Removes vertices while every ring stays within tolerance_mm of its original (the
//! largest distance from a removed vertex to the segment that replaces it). All rings of
//! all shapes are simplified together in one constrained triangulation, so no ring starts
//! to cross itself or another ring. Every ring keeps at least 3 vertices. Outer rings come
//! back counter-clockwise and holes clockwise. tolerance_mm <= 0 returns the input oriented.
std::vector<ShapeMm> simplify(const std::vector<ShapeMm>& shapes, double tolerance_mm);

}  // namespace scara::geometry
