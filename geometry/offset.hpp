#pragma once
// Offsets of outlines by a tool radius with round corners (CGAL Minkowski sums with a disc).
#include <cstddef>
#include <string>
#include <vector>

#include "geometry/polygon.hpp"

namespace scara::geometry {

//! A ring of the input that has no counterpart in the offset result.
struct VanishedRing {
  std::size_t shape = 0;  //!< index of the input shape
  int hole = -1;          //!< index of the hole in that shape, or -1 for its outer ring
  std::string reason;     //!< e.g. "hole is narrower than twice the radius 1.5 mm"
};

//! What offset() made and what it lost.
struct OffsetResult {
  //! The offset shapes, outer CCW and holes CW, in input order; an input shape may yield
  //! none (its outer ring vanished) or several (it split into pieces).
  std::vector<ShapeMm> shapes;
  //! For each output shape, the index of the input shape it came from.
  std::vector<std::size_t> source_shape;
  //! Rings that vanished (or merged away), never dropped silently.
  std::vector<VanishedRing> vanished;
  //! Input shapes that split into several pieces under a negative radius.
  std::vector<std::size_t> split_shapes;
};

//! Default largest distance in mm between a true offset arc and its polyline (the
//! polyline's vertices lie on the arc, its chords inside it).
inline constexpr double kDefaultArcToleranceMm = 0.01;

//! Offsets each shape separately by radius_mm: for radius_mm > 0 outer rings grow and
//! holes shrink (the tool path outside a part); for radius_mm < 0 outer rings shrink and
//! holes grow (inside a pocket). Corners that turn away from the material become circular
//! arcs of the radius, approximated by polylines within arc_tolerance_mm (CGAL's
//! approximated_offset_2 / approximated_inset_2, exact circle-segment arithmetic, so a
//! round tool's true path, unlike straight-skeleton offsets, which give mitred corners).
//! radius_mm == 0 returns the input oriented.
OffsetResult offset(const std::vector<ShapeMm>& shapes, double radius_mm,
                    double arc_tolerance_mm = kDefaultArcToleranceMm);

}  // namespace scara::geometry
