#pragma once
// Rebuilds sharp corners that blur and edge refinement rounded (internal).
#include "compiler/calibration/pixel_point.hpp"

namespace scara::compiler::vision {

//! Tuning of corner rebuilding.
struct CornerSharpening {
  double min_turn_deg = 20;       //!< corners turning less than this are left alone, degrees
  double trim_px = 5;             //!< points this close to a corner are not used to fit its edges, px
  double straight_rms_px = 0.12;  //!< an edge counts as straight when its line fit rms is below this, px
  double dp_tolerance_px = 0.7;   //!< Douglas-Peucker tolerance that finds corner candidates, px
};

//! For every corner between two straight edges (found by Douglas-Peucker, each edge a
//! total-least-squares line through its points away from the corners), replaces the
//! rounded points near the corner by the intersection of the two lines. Curves, short
//! edges and shallow corners are left untouched. Returns the number of corners rebuilt.
int sharpen_corners(RingPx& ring, const CornerSharpening& tuning);

}  // namespace scara::compiler::vision
