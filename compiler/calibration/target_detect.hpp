#pragma once
// Finding a printed target (target_pattern.hpp) in a photo: OpenCV's findCirclesGrid or
// findChessboardCornersSB, then which corner is (0, 0) by where the L marker is dark.
#include <opencv2/core/mat.hpp>

#include <optional>
#include <string>
#include <vector>

#include "compiler/calibration/calibration.hpp"
#include "compiler/calibration/target_pattern.hpp"
#include "base/expected.hpp"

namespace scara::compiler {

struct TargetPoint {
  int c = 0, r = 0;     //!< target grid indices
  PointPx p_img_px;     //!< undistorted (with a camera), else as found
};

//! The target's points with their indices, row by row. Fails when the pattern is not found or
//! the marker is not dark at exactly one of the four corners.
Expected<std::vector<TargetPoint>, std::string> find_target(const cv::Mat& photo_grey, const TargetSpec& spec,
                                                             const std::optional<CameraModel>& camera);

}  // namespace scara::compiler
