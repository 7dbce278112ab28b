#pragma once
// Warnings about a threshold mode that fails on this photo (internal to the vision stage).
#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>

#include <string>
#include <vector>

#include "compiler/vision/shared/vision_options.hpp"

namespace scara::compiler::vision {

//! One object the stage kept.
struct KeptObject {
  int number = 0;                  //!< as the stage's messages number it
  std::vector<cv::Point> outer;    //!< its outer contour in the mask, px
};

//! Report notes when the mask of `options.threshold` looks wrong:
//! - kept objects that do not stand out of the ground around them (ObjectLevels::stands_out):
//!   the mask follows background texture or lighting (e.g. Otsu on a small part);
//! - kept objects whose contrast is under a quarter of the strongest kept object's;
//! - objects of at least min_area_px, away from the border and standing out, that a second mode
//!   (auto, or otsu when the mode is auto) finds and the final `mask` misses: the note names it.
struct ThresholdCheck {
  std::vector<std::string> notes;
  //! Kept objects whose contrast with their ground is under 8 grey levels or twice its noise: not parts.
  std::vector<int> flat_objects;
};

ThresholdCheck threshold_warnings(const cv::Mat& photo, const cv::Mat& grey, const cv::Mat& mask,
                                            const std::vector<KeptObject>& kept, const VisionOptions& options,
                                            double min_area_px);

}  // namespace scara::compiler::vision
