#pragma once
// Sub-pixel outlines: boundary pixel centres moved onto the grey-level iso-line.
#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>

#include <vector>

#include "compiler/camera/pixel_point.hpp"

namespace scara::compiler::vision {

class WorkBudget;

//! What the refinement samples for one object: the photo's grey levels and, over the
//! object's bounding box only, the outward directions.
struct EdgeField {
  cv::Mat grey;       //!< CV_8U grey levels of the whole photo (shared, not copied)
  cv::Point origin;   //!< photo px of outward_x(0, 0)
  cv::Mat outward_x;  //!< CV_32F x component of the direction from object to ground, over the region
  cv::Mat outward_y;  //!< CV_32F y component
  int object_level = -1;  //!< the object's median grey 3 px inside (mid_level_mask.hpp), -1 if unknown
  int ground_level = -1;  //!< its ground's median grey 4-8 px outside, -1 if unknown
  WorkBudget* budget = nullptr;  //!< what the thin-bar fits may spend (spikes_and_slots.hpp), unlimited if null
};

//! The outward directions (gradient of the mask blurred with σ 2 px) over `region` (photo px,
//! clipped to the photo), equal to computing them on the whole photo and cutting out the region:
//! the blur reads the mask around the region, and reflects at the photo's border as before.
EdgeField edge_field(const cv::Mat& grey, const cv::Mat& mask, cv::Rect region);

//! Counts of what the refinement did to one ring.
struct RefineStats {
  int low_contrast = 0;  //!< points dropped: no edge of >= 8 grey levels across them
  int unrefined_rings = 0;  //!< rings left as the pixel-centre trace (fewer than 3 refined points)
  int loops_removed = 0; //!< small self-intersecting loops cut out after refinement
};

//! A refined ring and the blur its edges show.
struct RefinedRing {
  RingPx ring;
  //! σ (px) of the Gaussian blur that gives the edges' median steepness at the crossing
  //! (the share of the contrast within ±0.5 px of it); 0 when the ring was not refined.
  double blur_sigma_px = 0;
};

//! Moves each boundary pixel centre of a findContours ring along the outward direction to
//! the point where the grey level crosses the midpoint between the local object level
//! (2-3 px inside) and ground level (2-3 px outside); the result is a simple ring.
//! Every contour point must lie in the field's region.
RefinedRing refine_ring(const EdgeField& field, const std::vector<cv::Point>& contour, RefineStats& stats);

//! Cuts small loops out of a ring until no two of its edges cross.
RingPx remove_loops(RingPx ring, int& loops_removed);

}  // namespace scara::compiler::vision
