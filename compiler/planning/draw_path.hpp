#pragma once
// The drawn path of one ring as rest-to-rest runs of lines and corner arcs, in mm.
//
// Stop mode: every edge is its own run (the tool stops exactly at each vertex).
// Blend mode: one run from the seam round the ring back to the seam; every other vertex whose
// turn is below kMaxBlendTurnRad is replaced by the circular arc tangent to both edges whose
// distance from the vertex is at most blend_tol_mm, with tangent points no farther than half
// of either edge from the vertex (so neighbouring arcs never overlap); sharper turns stop, and
// a vertex where the path runs straight on (or a repeated point) needs nothing; an arc of radius
// below kMinBlendRadiusMm stops instead.
// Deviation: every path point lies within blend_tol_mm of the ring's polyline.
#include <span>
#include <vector>

#include "geometry/polygon.hpp"
#include "robot/units.hpp"

namespace scara::compiler {

inline constexpr double kMaxBlendTurnRad = robot::deg_to_rad(170.0);
//! A blend arc smaller than this (a tiny tol or a very short edge) is a stop instead, mm: the
//! tool would all but stop on it anyway, and the timing grid's derivatives (finite differences a
//! thousandth of the radius apart) would lose their digits below it.
inline constexpr double kMinBlendRadiusMm = 1e-3;

struct PathPiece {
  enum class Kind { line, arc };
  Kind kind = Kind::line;
  geometry::PointMm start;   //!< line: first point; arc: centre
  double dir_x = 1, dir_y = 0; //!< line: unit direction
  double radius_mm = 0;      //!< arc only
  double angle0_rad = 0;     //!< arc only: angle of the first point seen from the centre
  double turn = 1;           //!< arc only: +1 counter-clockwise, -1 clockwise
  double length_mm = 0;
  int vertex = 0;            //!< index (in the ring as drawn) of the vertex this piece starts at or rounds

  //! Point at arc length s from the piece's start; s may run past either end (same line/circle).
  geometry::PointMm at(double s) const;
};

using PathRun = std::vector<PathPiece>;

//! Runs of the closed ring `points` (drawn in this order from points[0]), or of the open path
//! from points[0] to its last point when `open` (both ends are stops).
std::vector<PathRun> draw_runs(const std::vector<geometry::PointMm>& points, bool blend, double blend_tol_mm,
                               bool open = false);

//! Distance (mm) from p to the segment a-b.
double distance_to_segment_mm(geometry::PointMm a, geometry::PointMm b, geometry::PointMm p);
//! Distance (mm) from p to the closed polyline through `points`.
double distance_to_ring_mm(std::span<const geometry::PointMm> points, geometry::PointMm p);
//! Distance (mm) from p to the open polyline through `points`.
double distance_to_open_path_mm(const std::vector<geometry::PointMm>& points, geometry::PointMm p);

}  // namespace scara::compiler
