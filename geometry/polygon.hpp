#pragma once
// Plain polygon types in robot millimetres (base frame). Pixels never use these types.
#include <vector>

namespace scara::geometry {

struct PointMm {
  double x_mm = 0;
  double y_mm = 0;
};

//! A closed ring: the last vertex joins the first and is not repeated.
struct RingMm {
  std::vector<PointMm> points;
};

//! One object: its outer ring (counter-clockwise) and its holes (clockwise).
struct ShapeMm {
  RingMm outer;
  std::vector<RingMm> holes;
};

}  // namespace scara::geometry
