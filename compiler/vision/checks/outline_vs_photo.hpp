#pragma once
// Features the photo shows that an object's outline does not follow (internal): the photo
// predicted from the outline, the object's and its ground's levels and the measured blur, and
// thin regions next to the outline where the photo differs from it by more than an outline a
// pixel off would leave (outline_vs_photo.cpp derives the levels from σ). This sees what
// the mask itself never had (a thin spike bent off the pixel grid, a slot the clean-up closed),
// which checks/outline_vs_mask.hpp cannot: it compares the outline with the mask.
#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>

#include <vector>

#include "compiler/camera/pixel_point.hpp"

namespace scara::compiler::vision {

//! One region of the photo the outline misses.
struct MissedFeature {
  PointPx where_px;        //!< its pixel farthest from the prediction, photo px
  double area_px2 = 0;     //!< the summed difference over the region in units of the contrast
                           //!< (the missed part's area whatever the blur)
  bool object_side = true; //!< the photo shows the object's level where the outline has ground
};

//! The object is the 8-connected component of `mask` (CV_8U over the whole photo `grey`) holding
//! `inside_px`, with bounding box `box`; `rings_px` its final outline (outer first, then holes),
//! in photo px; blur_sigma_px the outer ring's measured blur (0: nothing is checked).
std::vector<MissedFeature> missed_features(const cv::Mat& grey, const cv::Mat& mask, cv::Point inside_px, cv::Rect box,
                                           const std::vector<std::vector<PointPx>>& rings_px, double blur_sigma_px);

}  // namespace scara::compiler::vision
