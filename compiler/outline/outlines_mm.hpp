#pragma once
// Stage 2 of scara-cc: the vision stage's outlines (px) in robot mm.
//
//   outlines in px (compiler/vision) -> plane mapping (compiler/camera) -> orient (outer CCW,
//   holes CW) -> simplify (CGAL, geometry/simplify.hpp; centerlines by Douglas-Peucker).
#include <opencv2/core/mat.hpp>

#include <optional>
#include <vector>

#include "compiler/camera/lens.hpp"
#include "compiler/camera/plane_mapping.hpp"
#include "compiler/vision/pipeline.hpp"
#include "geometry/polygon.hpp"
#include "base/expected.hpp"

namespace scara::compiler {

//! The outlines in mm and the same outlines in (distorted) image pixels.
struct ContourResult {
  std::vector<geometry::ShapeMm> shapes_mm;  //!< robot mm, outer CCW, holes CW, simplified
  std::vector<ShapePx> shapes_px;            //!< the same outlines in the photo's px, for previews (before simplification)
  //! kCenterline: the strokes with two ends, robot mm, simplified (closed strokes are shapes_mm
  //! without holes), and the same in the photo's px for previews.
  std::vector<std::vector<geometry::PointMm>> open_paths_mm;
  std::vector<std::vector<PointPx>> open_paths_px;
  VisionReport report;  //!< the vision stage's, with this stage's check of the calibrated area
};

//! Maps the outlines to mm, orients and simplifies them within simplify_tolerance_mm. Closed
//! strokes of at least 3 points left after simplification become shapes without holes, the
//! others open paths. Fails when a point maps behind the homography's horizon. A check is added
//! when outlines reach outside the area the calibration covers.
Expected<ContourResult, VisionFailure> outlines_to_mm(OutlinesPx outlines, const Calibration& calibration,
                                                      const std::optional<CameraModel>& camera,
                                                      double simplify_tolerance_mm);

//! The vision stage (find_outlines), then outlines_to_mm with options.simplify_tolerance_mm.
Expected<ContourResult, VisionFailure> extract_outlines(const cv::Mat& photo_bgr_or_grey,
                                                        const Calibration& calibration,
                                                        const std::optional<CameraModel>& camera,
                                                        const VisionOptions& options);

}  // namespace scara::compiler
