#pragma once
// The paper's feature method: polygon vertices from Harris corners (internal).
#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>

#include <optional>
#include <vector>

#include "compiler/camera/pixel_point.hpp"
#include "compiler/vision/shared/vision_options.hpp"

namespace scara::compiler::vision {

//! Harris corners (cv::goodFeaturesToTrack with the Harris measure, quality relative to the
//! strongest corner near any of the rings), refined with cv::cornerSubPix, for a set of rings.
std::vector<cv::Point2f> harris_corners(const cv::Mat& grey, const std::vector<std::vector<cv::Point>>& rings,
                                        const VisionOptions& options);

//! The polygon whose vertices are the corners lying within harris_max_offset_px of the
//! sub-pixel ring, ordered along it; each vertex between two straight stretches of the
//! ring (turning at least 10°) is then moved to the intersection of their fitted lines.
//! Nothing when fewer than 3 corners lie on the ring, or when the ring strays more than
//! harris_max_deviation_px from the polygon away from the corners (a curve, or a missed corner).
std::optional<RingPx> harris_polygon(const RingPx& refined_ring, const std::vector<cv::Point2f>& corners,
                                     const VisionOptions& options);

}  // namespace scara::compiler::vision
