#pragma once
// The `scara-cc --emit contours` writer: outlines in robot mm as CSV.
#include <string>
#include <vector>

#include "geometry/polygon.hpp"

namespace scara::compiler {

//! CSV with the header `ring,role,x_mm,y_mm`: one row per vertex, rings numbered from 0
//! (each shape's outer ring, then its holes), role `outer` or `hole`, rings closed
//! implicitly, 4 fixed decimals, independent of the locale, same input -> same bytes.
std::string rings_csv(const std::vector<geometry::ShapeMm>& shapes);

}  // namespace scara::compiler
