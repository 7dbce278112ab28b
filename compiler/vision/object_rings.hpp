#pragma once
// One object's rings in ideal (undistorted) px: the mask's contours moved to the grey-level
// edge, corners rebuilt from their straight edges, and the features that cut away.
#include <opencv2/core/mat.hpp>

#include <optional>
#include <vector>

#include "compiler/camera/lens.hpp"
#include "compiler/camera/pixel_point.hpp"
#include "compiler/vision/checks/outline_vs_mask.hpp"
#include "compiler/vision/checks/outline_vs_photo.hpp"
#include "compiler/vision/pipeline.hpp"
#include "compiler/vision/edges/subpixel_edges.hpp"

namespace scara::compiler::vision {

//! An object as the mask's contour hierarchy gives it.
struct ObjectContours {
  const std::vector<cv::Point>* outer = nullptr;
  std::vector<const std::vector<cv::Point>*> holes;  //!< every hole, in hierarchy order
  cv::Rect box;                                      //!< the outer contour's bounding box, px
};

//! The rings of one object, ideal px, in the order of ObjectContours.
struct ObjectRings {
  RingPx outer;
  std::vector<RingPx> holes;          //!< empty when options.fill_holes
  std::vector<LostFeature> lost;      //!< features narrower than the refinement resolves, cut from its rings
  std::vector<MissedFeature> missed;  //!< features the photo shows beside its rings that they do not follow
};

//! What the refinement did over every object (for the stage's notes).
struct RefineTotals {
  RefineStats stats;
  int corners_rebuilt = 0;  //!< corners rebuilt sharp
  int fillet_arcs = 0;      //!< fillets kept as the arc of the smallest radius the photo allows

  RefineTotals& operator+=(const RefineTotals& o) {
    stats.low_contrast += o.stats.low_contrast;
    stats.unrefined_rings += o.stats.unrefined_rings;
    stats.loops_removed += o.stats.loops_removed;
    corners_rebuilt += o.corners_rebuilt;
    fillet_arcs += o.fillet_arcs;
    return *this;
  }
};

//! The contour itself as ideal px (undistorted when there is a camera model).
RingPx ideal_ring(const std::vector<cv::Point>& contour, const std::optional<CameraModel>& camera);

//! The object's rings as options ask (refined, sharpened, or the pixel-centre trace); the thin-bar
//! and fillet fits spend from budget when one is given (and are not tried once it is spent).
ObjectRings object_rings(const ObjectContours& object, const cv::Mat& grey, const cv::Mat& mask,
                         const std::optional<CameraModel>& camera, const VisionOptions& options, RefineTotals& totals,
                         WorkBudget* budget = nullptr);

}  // namespace scara::compiler::vision
