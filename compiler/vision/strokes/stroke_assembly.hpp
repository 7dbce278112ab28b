#pragma once
// Refined pieces of centerline joined through their junctions into strokes (internal to the
// stroke finder, compiler/vision/strokes/strokes.hpp).
#include <opencv2/core/types.hpp>

#include <vector>

#include "compiler/vision/strokes/strokes.hpp"

namespace scara::compiler::vision {

//! A refined piece of centerline between junctions or free ends, or a loop.
struct StrokePiece {
  std::vector<cv::Point2d> points;  //!< px, at least 2
  std::vector<double> width;        //!< px, one per point
  int node_a = -1;                  //!< junction at the first point, or -1 for a free end
  int node_b = -1;                  //!< junction at the last point, or -1
  bool closed = false;              //!< a loop without junctions
};

//! Places each junction where its branches' lines meet (node_centre[n] when they are
//! parallel), lets branches in opposite directions (within 60°) continue through it, best
//! pairs first, walks the pieces into strokes, rebuilds their corners, drops strokes shorter
//! than min_length_px, starts loops at their topmost-leftmost point and sorts the strokes by
//! their first point. Fills result.strokes and result.junctions (degree >= 3).
void assemble_strokes(const std::vector<StrokePiece>& pieces, const std::vector<cv::Point2d>& node_centre,
                      double min_length_px, StrokeResult& result);

}  // namespace scara::compiler::vision
