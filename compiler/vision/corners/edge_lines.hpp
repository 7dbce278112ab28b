#pragma once
// Total-least-squares lines through stretches of a ring, and what two of them make (internal).
#include <cstddef>
#include <optional>
#include <vector>

#include "compiler/camera/pixel_point.hpp"

namespace scara::compiler::vision {

//! A total-least-squares line through part of a ring.
struct EdgeLine {
  double cx_px = 0, cy_px = 0;  //!< a point on the line (the fitted points' centroid), px
  double dx = 1, dy = 0;        //!< unit direction, along the ring
  double rms_px = 0;            //!< rms distance of the fitted points from the line, px
  std::size_t first_used = 0;   //!< ring index of the first fitted point
  std::size_t last_used = 0;    //!< ring index of the last fitted point
  std::size_t count = 0;        //!< number of fitted points
  double spread_px = 0;         //!< rms distance of the fitted points from the centroid along the line, px
};

//! The line through ring[used] (indices in ring order), directed from `from` to `to`; nothing
//! if fewer than min_points (at least 2) points or they span less than 2.5 px.
std::optional<EdgeLine> line_through(const std::vector<PointPx>& ring, const std::vector<std::size_t>& used, PointPx from,
                                     PointPx to, std::size_t min_points = 4);

//! Arc length along ring[a..b] (indices modulo the size) at each of its points, px.
std::vector<double> arc_lengths(const std::vector<PointPx>& ring, std::size_t a, std::size_t b);

//! Fits the points of ring[a..b] (indices modulo the size, along the ring) that are more
//! than trim_px of arc length from both ends; nothing if fewer than 4 such points or they span
//! less than 2.5 px.
std::optional<EdgeLine> fit_edge_line(const std::vector<PointPx>& ring, std::size_t a, std::size_t b, double trim_px);

//! Standard error (px) of line's position, across it, at the point at along_px from its centroid:
//! the fit's scatter over its points, in its offset and in its angle.
double lateral_error_px(const EdgeLine& line, double along_px);

//! The intersection of two lines; nothing when they are (nearly) parallel.
std::optional<PointPx> intersect(const EdgeLine& a, const EdgeLine& b);

//! Signed turn from line a's direction to line b's, radians.
double turn_rad(const EdgeLine& a, const EdgeLine& b);

}  // namespace scara::compiler::vision
