#pragma once
// Object masks moved to the grey-level edge, wherever the first threshold stopped (internal).
#include <opencv2/core/mat.hpp>

#include <cstdlib>

namespace scara::compiler::vision {

//! An object's grey levels: its own (median 3 px inside) and its ground's (median 4-8 px outside).
struct ObjectLevels {
  int object_level = -1;    //!< -1 when the object has no pixel
  int ground_level = -1;    //!< -1 when nothing lies around it
  double ground_noise = 0;  //!< robust σ of the ground ring (1.4826 × median absolute deviation)
  int contrast() const { return std::abs(ground_level - object_level); }
  //! Stands out of its ground: levels differ by at least 8 grey levels and 5 × the ground's noise.
  bool stands_out() const;
};

//! The levels of one object; `object` is CV_8U (non-zero = object) over the same area as `grey`,
//! with at least 9 px of room around the object.
ObjectLevels object_levels(const cv::Mat& grey, const cv::Mat& object);

//! What mid_level_mask did.
struct MidLevelStats {
  int objects = 0;       //!< objects re-thresholded at their own mid level
  int pixels_added = 0;  //!< pixels the first mask missed (e.g. blurred spikes, tips)
  int pixels_removed = 0;  //!< pixels it had too many (e.g. slots the clean-up closed)
};

//! For each object of the mask (8-connected, at least 16 px), its object level (median grey
//! 3 px inside) and ground level (median grey 4-8 px outside) give a mid level; the object
//! becomes the pixels on its side of that level within reach_px of it, connected to it (objects
//! whose levels differ by less than 8 grey levels or 5 times the ground's noise stay); the
//! crests of parts and gaps thinner than the blur that the mid level broke are joined up. So a
//! fixed dark threshold that stops short of a blurred tip, or a clean-up that closes a thin
//! slot, no longer decides where the edge refinement looks.
cv::Mat mid_level_mask(const cv::Mat& mask, const cv::Mat& grey, bool dark_objects, int reach_px, MidLevelStats& stats);

}  // namespace scara::compiler::vision
