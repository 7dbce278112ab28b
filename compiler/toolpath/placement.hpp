#pragma once
// --scale and --place: a similarity about the outlines' area centroid, then a translation.
#include <vector>

#include "geometry/polygon.hpp"

namespace scara::compiler {

struct Placement {
  double scale = 1.0;    //!< uniform scale about the centroid
  double dx_mm = 0.0;    //!< translation after rotation, mm
  double dy_mm = 0.0;
  double rot_rad = 0.0;  //!< rotation about the centroid, counter-clockwise, rad
};

//! Area centroid (mm) of the material of all shapes: outer rings minus holes, by signed areas.
//! When the total area is zero (degenerate rings) the mean of all vertices.
geometry::PointMm area_centroid(const std::vector<geometry::ShapeMm>& shapes);

//! p' = c + scale R(rot) (p - c) + (dx, dy), c the centroid.
geometry::PointMm place_point(const Placement& placement, geometry::PointMm centroid, geometry::PointMm p);

//! Every ring point placed about area_centroid(shapes). Orientation is preserved (scale > 0).
std::vector<geometry::ShapeMm> place_shapes(const std::vector<geometry::ShapeMm>& shapes, const Placement& placement);

}  // namespace scara::compiler
