#include "compiler/vision/object_rings.hpp"

#include "compiler/vision/corners/corner_sharpening.hpp"
#include "compiler/vision/corners/fillet_fit.hpp"
#include "compiler/vision/checks/outline_vs_photo.hpp"
#include "compiler/vision/corners/wedge_fit.hpp"

#include <cmath>
#include <tuple>

namespace scara::compiler::vision {
namespace {

// A mask boundary this far from the refined outline (px) is a feature the outline cut across
// (the two agree within about 1 px elsewhere).
constexpr double kLostGapPx = 2.5;

std::vector<PointPx> to_px(const std::vector<cv::Point>& contour) {
  std::vector<PointPx> out;
  out.reserve(contour.size());
  for (const cv::Point& p : contour) out.push_back({static_cast<double>(p.x), static_cast<double>(p.y)});
  return out;
}

// A corner in the photo: its vertex and edge directions (a wedge stays a wedge under the lens and
// the tilt, locally), and the photo's px per ideal px there.
struct PhotoCorner {
  CornerRays rays;
  double photo_px_per_ideal_px = 1;
};

PhotoCorner in_photo(const CornerVertex& c, const std::optional<CameraModel>& camera) {
  constexpr double kRayPx = 8;
  const PointPx& v = c.vertex_px;
  std::vector<PointPx> seed_px{v, {v.x_px + kRayPx * c.a_dx, v.y_px + kRayPx * c.a_dy},
                               {v.x_px + kRayPx * c.b_dx, v.y_px + kRayPx * c.b_dy}};
  if (camera) seed_px = distort(*camera, seed_px);
  const auto ray = [&](const PointPx& q) {  // unit direction and length from the vertex
    const double dx = q.x_px - seed_px[0].x_px, dy = q.y_px - seed_px[0].y_px, length = std::hypot(dx, dy);
    return std::tuple{dx / length, dy / length, length};
  };
  const auto [a_dx, a_dy, a_length_px] = ray(seed_px[1]);
  const auto [b_dx, b_dy, b_length_px] = ray(seed_px[2]);
  return {{seed_px[0], a_dx, a_dy, b_dx, b_dy}, (a_length_px + b_length_px) / (2 * kRayPx)};
}

// A rebuilt acute corner's vertex from the blurred wedge fitted to the photo's pixels around it,
// back to ideal px.
std::optional<PointPx> vertex_from_photo(const CornerVertex& c, const cv::Mat& grey, const std::optional<CameraModel>& camera,
                                         double sigma_px) {
  const PhotoCorner corner = in_photo(c, camera);
  const auto fit = fit_wedge(grey, {corner.rays, sigma_px, c.reach_px * corner.photo_px_per_ideal_px + 2 * sigma_px});
  if (!fit) return std::nullopt;
  return camera ? undistort(*camera, {fit->vertex_px})[0] : fit->vertex_px;
}

// A corner's fillet radius from the photo's pixels around it, the edges held at the lines', in
// ideal px (max_radius_px too).
std::optional<FilletFit> fillet_from_photo(const CornerVertex& c, const cv::Mat& grey, const std::optional<CameraModel>& camera,
                                           double sigma_px, double max_radius_px, WorkBudget* budget) {
  const PhotoCorner corner = in_photo(c, camera);
  auto fit = fit_fillet(grey, {corner.rays, sigma_px, c.clear_px * corner.photo_px_per_ideal_px, max_radius_px * corner.photo_px_per_ideal_px},
                        budget);
  if (fit)
    for (double* r : {&fit->radius_px, &fit->radius_low_px, &fit->radius_high_px, &fit->searched_to_px}) *r /= corner.photo_px_per_ideal_px;
  return fit;
}

// Refined in the image, then undistorted: corners are rebuilt where straight edges are
// straight (ideal pinhole pixels). Also gives the ring's measured blur.
RefinedRing refined_ring(const EdgeField& field, const std::vector<cv::Point>& contour,
                         const std::optional<CameraModel>& camera, const VisionOptions& options, RefineTotals& totals,
                         std::vector<LostFeature>& lost) {
  RefinedRing refined = refine_ring(field, contour, totals.stats);
  RingPx& ring = refined.ring;
  if (camera) ring.points = undistort(*camera, ring.points);
  if (options.sharpen_corners && options.outline == OutlineMode::kSubpixel && refined.blur_sigma_px > 0) {
    CornerSharpening tuning;
    tuning.min_turn_deg = options.corner_min_turn_deg;
    tuning.blur_sigma_px = refined.blur_sigma_px;
    const auto refine = [&](const CornerVertex& c) { return vertex_from_photo(c, field.grey, camera, refined.blur_sigma_px); };
    const auto fillet = [&](const CornerVertex& c) {  // radii searched to 4 times the smallest kept round
      return fillet_from_photo(c, field.grey, camera, refined.blur_sigma_px, 4 * tuning.kept_fillet_px, field.budget);
    };
    const RebuiltCorners rebuilt = sharpen_corners(ring, tuning, refine, fillet);
    totals.corners_rebuilt += rebuilt.sharp;
    totals.fillet_arcs += rebuilt.arcs;
  }
  if (options.outline == OutlineMode::kSubpixel)
    for (const LostFeature& f : lost_features(ideal_ring(contour, camera).points, ring, kLostGapPx)) lost.push_back(f);
  return refined;
}

}  // namespace

RingPx ideal_ring(const std::vector<cv::Point>& contour, const std::optional<CameraModel>& camera) {
  RingPx ring{to_px(contour)};
  if (camera) ring.points = undistort(*camera, ring.points);
  return ring;
}

ObjectRings object_rings(const ObjectContours& object, const cv::Mat& grey, const cv::Mat& mask,
                         const std::optional<CameraModel>& camera, const VisionOptions& options, RefineTotals& totals,
                         WorkBudget* budget) {
  ObjectRings rings;
  if (!options.refine_edges) {
    rings.outer = ideal_ring(*object.outer, camera);
    if (!options.fill_holes)
      for (const auto* hole : object.holes) rings.holes.push_back(ideal_ring(*hole, camera));
    return rings;
  }
  // The outward directions over the object's bounding box (its holes lie inside it).
  EdgeField field = edge_field(grey, mask, object.box);
  field.budget = budget;
  RefinedRing outer = refined_ring(field, *object.outer, camera, options, totals, rings.lost);
  rings.outer = std::move(outer.ring);
  if (!options.fill_holes)
    for (const auto* hole : object.holes)
      rings.holes.push_back(refined_ring(field, *hole, camera, options, totals, rings.lost).ring);
  if (options.outline == OutlineMode::kSubpixel) {  // the final outline against the photo, in its px
    std::vector<std::vector<PointPx>> photo_px{rings.outer.points};
    for (const RingPx& hole : rings.holes) photo_px.push_back(hole.points);
    if (camera)
      for (auto& ring : photo_px) ring = distort(*camera, ring);
    rings.missed = missed_features(grey, mask, object.outer->front(), object.box, photo_px, outer.blur_sigma_px);
  }
  return rings;
}

}  // namespace scara::compiler::vision
