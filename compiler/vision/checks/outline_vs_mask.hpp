#pragma once
// Features of the mask that the refined outline cut across (internal): thin spikes and slots
// below the photo's resolution are reported, never lost silently.
#include <vector>

#include "compiler/camera/pixel_point.hpp"

namespace scara::compiler::vision {

//! One place where the mask's boundary runs away from the outline.
struct LostFeature {
  PointPx deepest;         //!< the mask boundary point farthest from the outline, px
  double depth_px = 0;     //!< its distance from the outline, px
};

//! Runs of consecutive mask boundary points (a closed ring) farther than max_gap_px from the
//! outline's polyline, one per run.
std::vector<LostFeature> lost_features(const std::vector<PointPx>& mask_boundary, const RingPx& outline,
                                       double max_gap_px);

}  // namespace scara::compiler::vision
