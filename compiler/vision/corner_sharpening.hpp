#pragma once
// Rebuilds sharp corners that blur and edge refinement rounded (internal).
#include <cstddef>
#include <optional>
#include <vector>

#include "compiler/calibration/pixel_point.hpp"

namespace scara::compiler::vision {

//! Tuning of corner rebuilding.
struct CornerSharpening {
  double min_turn_deg = 20;       //!< corners turning less than this are left alone, degrees
  double trim_px = 5;             //!< points this close to a corner are not used to fit its edges, px
  double straight_rms_px = 0.2;   //!< an edge counts as straight when its line fit rms is below this, px
  //! A sharp corner blurred by the optics keeps a refined point within about this much (px),
  //! divided by sin(interior angle / 2), of the rebuilt vertex; a farther outline is a real
  //! fillet and is left round (fillets under ~5 px radius on a 90° corner cannot be told from blur and may be rebuilt sharp).
  double max_rounding_px = 2.0;
  double dp_tolerance_px = 0.7;   //!< Douglas-Peucker tolerance that finds corner candidates, px
};

//! A total-least-squares line through part of a ring.
struct EdgeLine {
  double cx_px = 0, cy_px = 0;  //!< a point on the line (the fitted points' centroid), px
  double dx = 1, dy = 0;        //!< unit direction, along the ring
  double rms_px = 0;            //!< rms distance of the fitted points from the line, px
  std::size_t first_used = 0;   //!< ring index of the first fitted point
  std::size_t last_used = 0;    //!< ring index of the last fitted point
};

//! Fits the points of ring[a..b] (indices modulo the size, along the ring) that are more
//! than trim_px of arc length from both ends; nothing if fewer than 5 such points.
std::optional<EdgeLine> fit_edge_line(const std::vector<PointPx>& ring, std::size_t a, std::size_t b, double trim_px);

//! The intersection of two lines; nothing when they are (nearly) parallel.
std::optional<PointPx> intersect(const EdgeLine& a, const EdgeLine& b);

//! Signed turn from line a's direction to line b's, radians.
double turn_rad(const EdgeLine& a, const EdgeLine& b);

//! For every corner between two straight edges (found by Douglas-Peucker, each edge a
//! total-least-squares line through its points away from the corners), replaces the
//! rounded points near the corner by the intersection of the two lines. Curves, short
//! edges, shallow corners and fillets wider than the blur are left untouched. Returns the number of corners rebuilt.
int sharpen_corners(RingPx& ring, const CornerSharpening& tuning);

}  // namespace scara::compiler::vision
