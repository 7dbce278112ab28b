#pragma once
// Features of the mask that the refined outline cut across (internal): thin spikes and slots
// below the photo's resolution are reported, never lost silently.
#include <functional>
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

//! The runs themselves, for any measure of a point's distance from the outline (gap, px): the
//! deepest point of each run of consecutive points farther than max_gap_px. The scan starts at a
//! point near the outline, so no run is split by the ring's seam.
std::vector<LostFeature> runs_away_from_outline(const std::vector<PointPx>& mask_boundary,
                                                const std::function<double(const PointPx&)>& gap, double max_gap_px);

}  // namespace scara::compiler::vision
