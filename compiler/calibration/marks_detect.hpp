#pragma once
// Finding the drawn calibration crosses in a photo (compiler/calibration/marks_layout.hpp).
//
//   strokes (compiler/vision/strokes) -> undistorted -> grouped by touching -> per group the
//   two directions of its pieces (mean of the quadrupled angles) -> a straight line fitted to
//   each bar's centreline points, weighted by arc length, without the points near the other
//   bar (the centroid is skewed where the strokes meet) -> the crossing, sub-pixel.
// A group that is not two straight bars crossing is rejected with the reason.
#include <opencv2/core/mat.hpp>

#include <optional>
#include <string>
#include <vector>

#include "compiler/calibration/calibration.hpp"
#include "compiler/calibration/line_fit.hpp"
#include "compiler/camera/pixel_point.hpp"
#include "base/expected.hpp"

namespace scara::compiler {

//! One bar of a cross: its centreline and how far it reaches on either side of the crossing.
struct CrossBar {
  FittedLine line;              //!< undistorted px
  double reach_forward_px = 0;  //!< along line.direction from the crossing
  double reach_back_px = 0;     //!< against it
};

struct FoundCross {
  PointPx centre_px;            //!< the crossing of the bars, undistorted px
  PointPx photo_px;             //!< the same in the photo (distorted), for messages
  CrossBar bars[2];
  //! Standard uncertainty of centre_px along each image axis, px: from the photo itself, how far
  //! apart the two arms of each bar, fitted apart, place the bar at the crossing (whatever
  //! scatters the centreline), and the method's floor that no scatter shows (kCentreFloorPx in
  //! marks_detect.cpp, measured on noise-free photos).
  double centre_sigma_px = 0;
};

struct RejectedBlot {
  PointPx photo_px;  //!< where (photo px)
  std::string why;
};

struct MarkFinding {
  std::vector<FoundCross> crosses;  //!< by photo position (y, then x)
  std::vector<RejectedBlot> rejected;
};

//! Finds the crosses of an 8-bit grey or BGR photo. Fails only when no stroke is found at all.
Expected<MarkFinding, std::string> find_crosses(const cv::Mat& photo, const std::optional<CameraModel>& camera);

}  // namespace scara::compiler
