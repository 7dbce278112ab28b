#pragma once
// Image points in pixels: x right, y down, origin at the centre of the top-left pixel
// (OpenCV's convention). Millimetres never use this type.
#include <cmath>
#include <vector>

namespace scara::compiler {

struct PointPx {
  double x_px = 0;
  double y_px = 0;
};

//! Distance between two image points, px.
inline double distance_px(PointPx a, PointPx b) { return std::hypot(a.x_px - b.x_px, a.y_px - b.y_px); }

//! A closed ring in pixels (the last vertex joins the first and is not repeated).
struct RingPx {
  std::vector<PointPx> points;
};

//! One object in pixels: its outer ring and its holes, orientation as found in the image.
struct ShapePx {
  RingPx outer;
  std::vector<RingPx> holes;
};

}  // namespace scara::compiler
