#pragma once
// Dilation and erosion of a mask by OpenCV's elliptic disc, row by row, and growth within a mask
// (internal).
#include <opencv2/core/mat.hpp>

namespace scara::compiler::vision {

//! cv::dilate of a CV_8U mask (non-zero = set) by getStructuringElement(MORPH_ELLIPSE, 2r+1),
//! pixel for pixel, as 0 or 255; nothing is set beyond the mask's edge. `radius` is 1 to 254.
cv::Mat dilated_by_disc(const cv::Mat& mask, int radius);

//! cv::erode of a CV_8U mask by the same disc, as 0 or 255; everything is set beyond the edge.
cv::Mat eroded_by_disc(const cv::Mat& mask, int radius);

//! The pixels of `within` at most `steps` 8-connected steps inside it from a pixel of `seeds` (a
//! subset of it), as 0 or 255: `seeds` dilated by a 3 x 3 square and cut to `within`, `steps`
//! times over, as a breadth-first walk that visits each pixel once. Both are CV_8U, 0 or 255.
cv::Mat grown_within(const cv::Mat& seeds, const cv::Mat& within, int steps);

}  // namespace scara::compiler::vision
