#pragma once
// Stage 1 of scara-cc: a photo of dark parts on a light ground -> outlines in px.
//
//   photo (BGR or grey) -> object mask (threshold, clean-up) -> objects with holes (contour
//   hierarchy) -> edges refined to sub-pixel (grey-level iso-line) or Harris corners ->
//   undistort (CameraModel). compiler/outline maps them to mm and simplifies them.
#include <opencv2/core/mat.hpp>

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "compiler/camera/lens.hpp"
#include "compiler/camera/plane_mapping.hpp"
#include "compiler/camera/pixel_point.hpp"
#include "compiler/vision/shared/vision_options.hpp"
#include "compiler/vision/strokes/strokes.hpp"
#include "compiler/vision/vision_failure.hpp"
#include "compiler/option_error.hpp"
#include "geometry/polygon.hpp"
#include "base/expected.hpp"

namespace scara::compiler {

//! Counts and notes of what the stage did (for the report and the program header).
struct VisionReport {
  int objects_found = 0;        //!< connected objects in the cleaned mask
  int skipped_at_border = 0;    //!< objects left out because they touch the border
  int removed_small = 0;        //!< objects under min_area_mm2
  int holes_found = 0;          //!< holes kept in the outlines
  int holes_filled_small = 0;   //!< holes under min_hole_area_mm2 (filled)
  int threshold_level = -1;     //!< grey level Otsu/auto picked, or -1
  double mask_fraction = 0;     //!< share of the image the mask covers (0-1)
  //! The model fits' work, in evaluations of a thin bar's level (vision/shared/work_budget.hpp); over
  //! the budget a photo of its size has, the stage fails (kOutlineFailed).
  long long fit_evaluations = 0;
  //! What the stage did, one line each, nothing to act on (corners rebuilt, the mask moved).
  std::vector<std::string> notes;
  //! What a person should look at in the preview before running, one line each: border objects,
  //! features cut or missed, weak edges, the threshold's doubts, parts outside the calibration.
  std::vector<std::string> checks;
};

//! The stage's result: outlines in pixels, in a fixed order (objects by the top-left corner of
//! their bounding box in the image, y then x), or with kCenterline the photo's strokes.
struct OutlinesPx {
  std::vector<ShapePx> shapes_ideal_px;  //!< undistorted px (the plane mapping's input), orientation as found
  std::vector<ShapePx> shapes_px;        //!< the same outlines in the photo's px, for previews
  bool centerlines = false;              //!< kCenterline: strokes, not shapes
  std::vector<StrokePx> strokes;         //!< kCenterline: the strokes in the photo's px (vision/strokes/strokes.hpp)
  int junction_count = 0;                //!< kCenterline: where three or more strokes meet
  VisionReport report;
};

//! Runs the stage on an 8-bit BGR or grey photo (or linear 16-bit from linear_photo). The
//! calibration is read only to refuse a photo it cannot map and to measure areas against the
//! mm² options; the outlines stay in px.
Expected<OutlinesPx, VisionFailure> find_outlines(const cv::Mat& photo_bgr_or_grey, const Calibration& calibration,
                                                  const std::optional<CameraModel>& camera, const VisionOptions& options);

}  // namespace scara::compiler
