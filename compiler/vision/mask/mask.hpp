#pragma once
// The object mask: which pixels belong to parts (internal to the vision stage).
#include <opencv2/core/mat.hpp>

#include "compiler/vision/shared/vision_options.hpp"

namespace scara::compiler::vision {

//! 8-bit grey version of a BGR, BGRA or grey photo: of an 8-bit photo as it is, of a linear
//! 16-bit one (linear_photo) in linear light rounded to 8 bits, which every stage reads.
cv::Mat to_grey(const cv::Mat& photo);

//! A linear 16-bit photo rounded to 8 bits of the same channels; an 8-bit photo as it is.
cv::Mat eight_bit(const cv::Mat& photo);

//! A binary mask (255 = object) and the level an automatic threshold picked.
struct ObjectMask {
  cv::Mat mask;              //!< CV_8U, 0 or 255, same size as the photo
  int threshold_level = -1;  //!< grey level picked by Otsu/auto, else -1
};

//! Thresholds the photo as the options say, then opens and closes the mask.
ObjectMask object_mask(const cv::Mat& photo, const cv::Mat& grey, const VisionOptions& options);

}  // namespace scara::compiler::vision
