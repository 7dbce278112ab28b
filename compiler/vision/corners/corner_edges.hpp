#pragma once
// Where a ring's corners lie between straight edges, and their edges' lines (internal).
#include <vector>

#include "compiler/camera/pixel_point.hpp"
#include "compiler/vision/corners/corner_sharpening.hpp"
#include "compiler/vision/corners/edge_lines.hpp"

namespace scara::compiler::vision {

//! A corner between two straight edges of a ring, in ring order.
struct EdgeCorner {
  EdgeLine in, out;         //!< the edges' fine lines (beyond the corner's reach, or a short edge's rough line)
  PointPx rough_vertex_px;  //!< the rough lines' intersection
  double reach_px = 0;      //!< how far from the vertex the corner disturbs its edges (corner_model.hpp)
};

//! The corners of ring (ideal px) between edges that are straight (rms within
//! tuning.straight_rms_px) and whose rough lines turn by at least tuning.min_turn_deg: candidates by
//! Douglas-Peucker, pieces too short to fit merged or spanned, each edge's line refitted beyond
//! the reach of its corners at the ring's blur. Empty for rings of fewer than 12 points.
std::vector<EdgeCorner> corners_between_edges(const std::vector<PointPx>& ring, const CornerSharpening& tuning);

}  // namespace scara::compiler::vision
