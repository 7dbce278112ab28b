// The vision stage: photo -> outlines in px (see pipeline.hpp for the stages).
#include "compiler/vision/pipeline.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "compiler/vision/corners/harris_outline.hpp"
#include "compiler/vision/mask/mask.hpp"
#include "compiler/vision/mask/mid_level_mask.hpp"
#include "compiler/vision/object_rings.hpp"
#include "compiler/vision/shared/parallel_work.hpp"
#include "compiler/vision/checks/threshold_check.hpp"
#include "compiler/vision/shared/work_budget.hpp"
#include "geometry/ring_ops.hpp"
#include "base/number_text.hpp"

namespace scara::compiler {
namespace {

using Failure = VisionFailure;

// The model evaluations the fits of one photo may make (vision/shared/work_budget.hpp): a fixed part
// and a part per pixel. The sample photos need at most 36 a pixel, 5.4 million (smarties.png,
// `vision_work_bench`); at about 115 ns of CPU each, a 1280x720 photo's fits stop within 5 s.
constexpr std::int64_t kFitEvaluationsFixed = 16'000'000;
constexpr std::int64_t kFitEvaluationsPerPixel = 32;

std::int64_t fit_budget(cv::Size size) {
  return kFitEvaluationsFixed + kFitEvaluationsPerPixel * static_cast<std::int64_t>(size.width) * size.height;
}

// How far an object's mid level may move its mask, px: a dark fixed threshold stops up to
// ~12 px short of a blurred 25° tip at the reference camera's blur.
constexpr int kMidLevelReachPx = 16;

using Kind = VisionFailure::Kind;

Unexpected<Failure> failure(Kind kind, std::string message, int object = -1) {
  return Unexpected(Failure{kind, std::move(message), object});
}

using scara::format_fixed;

// What to try when a mode finds nothing: the other automatic mode, or auto.
std::string better_mode_hint(ThresholdMode mode) {
  if (mode == ThresholdMode::kAuto) return " (try --threshold otsu, or grey:T between the parts' and the ground's level)";
  return " (try --threshold auto)";
}

std::optional<std::string> check_options(const VisionOptions& o) {
  auto range_ok = [](Range255 r) { return 0 <= r.min && r.min <= r.max && r.max <= 255; };
  if (!range_ok(o.hue) || !range_ok(o.saturation) || !range_ok(o.luminance))
    return "HLS ranges must satisfy 0 <= min <= max <= 255";
  if (o.grey_level < 0 || o.grey_level > 255) return "grey_level must be 0-255";
  if (o.adaptive_block_px < 3 || o.adaptive_block_px % 2 == 0) return "adaptive_block_px must be odd and >= 3";
  if (o.flatten_kernel_px < 0) return "flatten_kernel_px must be >= 0";
  if (o.open_px < 0 || o.close_px < 0 || o.open_px > 50 || o.close_px > 50) return "open_px and close_px must be 0-50";
  if (!(o.min_area_mm2 >= 0) || !(o.min_hole_area_mm2 >= 0)) return "minimum areas must be >= 0 mm²";
  if (!(o.simplify_tolerance_mm >= 0) || o.simplify_tolerance_mm > 5) return "simplify_tolerance_mm must be 0-5 mm";
  if (!(o.harris_quality > 0 && o.harris_quality < 1)) return "harris_quality must be in (0, 1)";
  if (!(o.harris_min_distance_px >= 1)) return "harris_min_distance_px must be >= 1";
  if (!(o.harris_max_offset_px >= 0.5)) return "harris_max_offset_px must be >= 0.5";
  if (!(o.harris_max_deviation_px > 0)) return "harris_max_deviation_px must be > 0";
  return std::nullopt;
}

// Area of one pixel at the photo's centre, mm² (for px areas from the mm² options).
double mm2_per_px2(const Calibration& calibration, cv::Size size) {
  const PointPx c{size.width / 2.0, size.height / 2.0};
  const auto o = px_to_mm(calibration, c);
  const auto x = px_to_mm(calibration, {c.x_px + 1, c.y_px});
  const auto y = px_to_mm(calibration, {c.x_px, c.y_px + 1});
  const double area = std::abs((x.x_mm - o.x_mm) * (y.y_mm - o.y_mm) - (x.y_mm - o.y_mm) * (y.x_mm - o.x_mm));
  return area > 0 ? area : 1.0;
}

// The threshold's mask with each object's boundary at its own mid level, or why there is none.
struct MidLevelMask {
  cv::Mat mask;
  vision::MidLevelStats mid_level;
};

Expected<MidLevelMask, Failure> mid_level_objects_mask(const cv::Mat& photo, const cv::Mat& grey,
                                                       const VisionOptions& options,
                                                       VisionReport& report) {
  vision::ObjectMask thresholded = vision::object_mask(photo, grey, options);
  MidLevelMask out{std::move(thresholded.mask), {}};
  report.threshold_level = thresholded.threshold_level;
  const double selected = cv::countNonZero(out.mask);
  report.mask_fraction = selected / static_cast<double>(out.mask.total());
  if (selected == 0)
    return failure(Kind::kEmptyMask, std::string("the threshold (") + threshold_name(options.threshold) +
                                         ") selected no pixel: no " + (options.dark_objects ? "dark" : "light") +
                                         " object, or wrong ranges" + better_mode_hint(options.threshold));
  if (report.mask_fraction > 0.9)
    return failure(Kind::kFullMask, "the threshold (" + std::string(threshold_name(options.threshold)) + ") selected " +
                                        format_fixed(100 * report.mask_fraction, 1) +
                                        "% of the image: the photo is all dark or the ranges are wrong");
  // The refinement looks ±2.5 px around the mask's boundary: put that boundary at each
  // object's own mid level first, wherever the threshold stopped.
  if (options.refine_edges && options.outline == OutlineMode::kSubpixel)
    out.mask = vision::mid_level_mask(out.mask, grey, options.dark_objects, kMidLevelReachPx, out.mid_level);
  return out;
}

// The mask's contours and its objects (outer contours with their holes), in the stage's order:
// by the top-left corner of the bounding box (y, then x).
struct Objects {
  std::vector<std::vector<cv::Point>> contours;
  std::vector<vision::ObjectContours> objects;
};

Objects find_objects(const cv::Mat& mask) {
  Objects found;
  std::vector<cv::Vec4i> hierarchy;
  cv::findContours(mask, found.contours, hierarchy, cv::RETR_CCOMP, cv::CHAIN_APPROX_NONE);
  for (std::size_t i = 0; i < found.contours.size(); ++i) {
    if (hierarchy[i][3] != -1) continue;
    vision::ObjectContours object;
    object.outer = &found.contours[i];
    object.box = cv::boundingRect(found.contours[i]);
    for (int h = hierarchy[i][2]; h != -1; h = hierarchy[static_cast<std::size_t>(h)][0])
      object.holes.push_back(&found.contours[static_cast<std::size_t>(h)]);
    found.objects.push_back(std::move(object));
  }
  std::stable_sort(found.objects.begin(), found.objects.end(), [](const auto& a, const auto& b) {
    return a.box.y != b.box.y ? a.box.y < b.box.y : a.box.x < b.box.x;
  });
  return found;
}

// An object the stage keeps: its rings in ideal px.
struct Kept {
  int number = 0;
  const std::vector<cv::Point>* outer_contour = nullptr;
  std::vector<const std::vector<cv::Point>*> hole_contours;  // of the kept holes
  ShapePx shape_px;
};

std::string lost_features_note(int number, const std::vector<vision::LostFeature>& lost) {
  const auto deepest = *std::max_element(lost.begin(), lost.end(),
                                         [](const auto& a, const auto& b) { return a.depth_px < b.depth_px; });
  return "object " + std::to_string(number) + ": " + std::to_string(lost.size()) + " feature" +
         (lost.size() > 1 ? "s" : "") +
         " narrower than the edge refinement resolves (about 4 px) cut from the outline, the deepest " +
         format_fixed(deepest.depth_px, 1) + " px near px " + format_fixed(deepest.deepest.x_px, 0) + "," +
         format_fixed(deepest.deepest.y_px, 0);
}

std::string missed_features_note(int number, const std::vector<vision::MissedFeature>& missed) {
  const auto largest = *std::max_element(missed.begin(), missed.end(),
                                         [](const auto& a, const auto& b) { return a.area_px2 < b.area_px2; });
  return "object " + std::to_string(number) + ": " + std::to_string(missed.size()) + " feature" +
         (missed.size() > 1 ? "s" : "") + " the photo shows not followed by the outline (below the photo's resolution?), the largest " +
         format_fixed(largest.area_px2, 1) + " px² of " + (largest.object_side ? "part outside" : "ground inside") +
         " it near px " + format_fixed(largest.where_px.x_px, 0) + "," + format_fixed(largest.where_px.y_px, 0);
}

bool touches_border(const cv::Rect& box, cv::Size photo_size) {
  return box.x <= 0 || box.y <= 0 || box.x + box.width >= photo_size.width || box.y + box.height >= photo_size.height;
}

// Object `number` kept (with its holes above the minimum area), or nothing when it is too small
// or skipped at the border (counted and noted in report; its rings unrefined), or a failure.
Expected<std::optional<Kept>, Failure> keep_object(int number, const vision::ObjectContours& object,
                                                   vision::ObjectRings rings, cv::Size photo_size,
                                                   const Calibration& calibration, const VisionOptions& options,
                                                   VisionReport& report) {
  Kept k{number, object.outer, {}, {std::move(rings.outer), {}}};
  const auto outer_mm = px_to_mm_in_reach(calibration, k.shape_px.outer.points);
  if (!outer_mm)
    return failure(Kind::kBadMapping,
                   "object " + std::to_string(number) + " lies partly behind the horizon of the calibration's homography",
                   number);
  double area = std::abs(geometry::signed_area_mm2(*outer_mm));
  for (std::size_t h = 0; h < rings.holes.size(); ++h) {
    const auto hole_mm = px_to_mm_in_reach(calibration, rings.holes[h].points);
    if (!hole_mm)
      return failure(Kind::kBadMapping, "a hole of object " + std::to_string(number) + " maps behind the horizon", number);
    const double hole_area = std::abs(geometry::signed_area_mm2(*hole_mm));
    if (hole_area < options.min_hole_area_mm2) {
      ++report.holes_filled_small;
      continue;
    }
    area -= hole_area;
    k.hole_contours.push_back(object.holes[h]);
    k.shape_px.holes.push_back(std::move(rings.holes[h]));
  }
  if (area < options.min_area_mm2) {
    ++report.removed_small;
    return std::optional<Kept>{};
  }
  const cv::Rect& box = object.box;
  if (touches_border(box, photo_size)) {
    const std::string where = "object " + std::to_string(number) + " (" + format_fixed(area, 1) +
                              " mm², bounding box at x " + std::to_string(box.x) + ".." +
                              std::to_string(box.x + box.width - 1) + " px, y " + std::to_string(box.y) + ".." +
                              std::to_string(box.y + box.height - 1) + " px) touches the image border";
    if (options.border == BorderPolicy::kFail) return failure(Kind::kBorderObject, where, number);
    if (options.border == BorderPolicy::kSkip) {
      ++report.skipped_at_border;
      report.checks.push_back(where + ": skipped");
      return std::optional<Kept>{};
    }
    report.checks.push_back(where + ": kept");
  }
  if (!rings.lost.empty()) report.checks.push_back(lost_features_note(number, rings.lost));
  if (!rings.missed.empty()) report.checks.push_back(missed_features_note(number, rings.missed));
  return std::optional<Kept>(std::move(k));
}

std::string nothing_kept_message(const VisionOptions& options, const VisionReport& report) {
  std::string message = "no object above the minimum area " + format_fixed(options.min_area_mm2, 1) + " mm²";
  if (options.border == BorderPolicy::kSkip && report.skipped_at_border > 0) message += " away from the image border";
  message += " (found " + std::to_string(report.objects_found) + ": " + std::to_string(report.removed_small) +
             " too small, " + std::to_string(report.skipped_at_border) + " at the border)";
  return message;
}

// Objects that hardly differ from the ground around them are texture, lighting or clutter, not
// parts: the default mode leaves them out (and says so), and fails when nothing else is left; a
// mode chosen by hand keeps them with the threshold check's note.
std::optional<Failure> leave_out_flat_objects(std::vector<Kept>& kept, const std::vector<int>& flat,
                                              const VisionOptions& options, VisionReport& report) {
  if (flat.empty() || options.threshold != ThresholdMode::kAuto) return std::nullopt;
  if (flat.size() == kept.size())
    return Failure{Kind::kNoObject,
                   "none of the " + std::to_string(kept.size()) + " objects the threshold (" +
                       threshold_name(options.threshold) +
                       ") found stands out of the ground around them: they are texture, lighting or clutter, not parts" +
                       better_mode_hint(options.threshold)};
  std::erase_if(kept, [&](const Kept& k) { return std::find(flat.begin(), flat.end(), k.number) != flat.end(); });
  report.checks.push_back(std::to_string(flat.size()) + " of those objects left out: not parts");
  return std::nullopt;
}

// Harris mode: each kept ring becomes the polygon of the Harris corners on it (which must map in
// front of the horizon), or stays the sub-pixel outline; returns how many stayed.
Expected<int, Failure> harris_polygons(std::vector<Kept>& kept, const cv::Mat& grey,
                                       const std::optional<CameraModel>& camera, const Calibration& calibration,
                                       const VisionOptions& options) {
  std::vector<std::vector<cv::Point>> rings;
  for (const Kept& k : kept) {
    rings.push_back(*k.outer_contour);
    for (const auto* hole : k.hole_contours) rings.push_back(*hole);
  }
  std::vector<cv::Point2f> corners = vision::harris_corners(grey, rings, options);
  if (camera && !corners.empty()) {
    std::vector<PointPx> points;
    for (const cv::Point2f& c : corners) points.push_back({c.x, c.y});
    points = undistort(*camera, points);
    for (std::size_t i = 0; i < corners.size(); ++i)
      corners[i] = cv::Point2f(static_cast<float>(points[i].x_px), static_cast<float>(points[i].y_px));
  }
  int fallbacks = 0;
  for (Kept& k : kept) {
    const auto polygon_of = [&](RingPx& ring_px) -> std::optional<Failure> {
      auto polygon = vision::harris_polygon(ring_px, corners, options);
      if (!polygon) {
        ++fallbacks;
        return std::nullopt;
      }
      if (!px_to_mm_in_reach(calibration, polygon->points))
        return Failure{Kind::kBadMapping, "object " + std::to_string(k.number) + " maps behind the horizon", k.number};
      ring_px = std::move(*polygon);
      return std::nullopt;
    };
    if (auto f = polygon_of(k.shape_px.outer)) return Unexpected(std::move(*f));
    for (RingPx& hole : k.shape_px.holes)
      if (auto f = polygon_of(hole)) return Unexpected(std::move(*f));
  }
  return fallbacks;
}

void add_refinement_notes(const vision::RefineTotals& totals, const vision::MidLevelStats& mid_level,
                          int harris_fallbacks, VisionReport& report) {
  const vision::RefineStats& stats = totals.stats;
  if (stats.low_contrast > 0)
    report.checks.push_back(std::to_string(stats.low_contrast) +
                            " boundary points had no edge of 8 grey levels across them and were dropped");
  if (stats.unrefined_rings > 0)
    report.checks.push_back(std::to_string(stats.unrefined_rings) +
                            " rings had almost no edge contrast and keep the pixel-centre trace");
  if (stats.loops_removed > 0)
    report.notes.push_back(std::to_string(stats.loops_removed) + " small loops were cut from refined outlines");
  if (mid_level.pixels_added + mid_level.pixels_removed > 0)
    report.notes.push_back("the mask moved to the objects' mid grey level: " + std::to_string(mid_level.pixels_added) +
                           " px added, " + std::to_string(mid_level.pixels_removed) + " px removed");
  if (totals.corners_rebuilt > 0)
    report.notes.push_back(std::to_string(totals.corners_rebuilt) + " corners rebuilt from their straight edges");
  if (totals.fillet_arcs > 0)
    report.notes.push_back(std::to_string(totals.fillet_arcs) + " fillets kept as the arc of the smallest radius the photo allows");
  if (harris_fallbacks > 0)
    report.notes.push_back(std::to_string(harris_fallbacks) +
                           " rings are not Harris polygons (fewer than 3 corners, or the outline strays from the polygon) "
                           "and use the sub-pixel outline instead");
}

std::optional<Failure> input_problem(const cv::Mat& photo, const Calibration& calibration,
                                     const std::optional<CameraModel>& camera, const VisionOptions& options) {
  if (photo.empty()) return Failure{Kind::kBadImage, "the photo is empty"};
  if ((photo.depth() != CV_8U && photo.depth() != CV_16U) ||
      (photo.channels() != 1 && photo.channels() != 3 && photo.channels() != 4))
    return Failure{Kind::kBadImage, "the photo must be 8-bit or (linear) 16-bit grey, BGR or BGRA"};
  if (photo.cols < 16 || photo.rows < 16) return Failure{Kind::kBadImage, "the photo is smaller than 16x16 px"};
  if (auto problem = check_options(options)) return Failure{Kind::kBadOptions, *problem};
  if (auto problem = photo_size_problem(calibration, photo.cols, photo.rows)) return Failure{Kind::kBadImage, *problem};
  if (auto problem = mapping_problem(calibration, photo.cols, photo.rows)) return Failure{Kind::kBadMapping, *problem};
  if (camera && (camera->image_width_px != photo.cols || camera->image_height_px != photo.rows))
    return Failure{Kind::kBadImage, "the photo is " + std::to_string(photo.cols) + "x" + std::to_string(photo.rows) +
                                        " px but the camera model was calibrated at " +
                                        std::to_string(camera->image_width_px) + "x" +
                                        std::to_string(camera->image_height_px)};
  return std::nullopt;
}

// Centerline mode: the photo's strokes, in its px.
Expected<OutlinesPx, Failure> find_centerlines(const cv::Mat& photo) {
  auto strokes = find_strokes(photo, StrokeOptions{});
  if (!strokes) return failure(Kind::kNoObject, strokes.error().message);
  OutlinesPx out;
  out.centerlines = true;
  out.strokes = std::move(strokes->strokes);
  out.junction_count = static_cast<int>(strokes->junctions.size());
  return out;
}

}  // namespace

Expected<OutlinesPx, VisionFailure> find_outlines(const cv::Mat& photo, const Calibration& calibration,
                                                  const std::optional<CameraModel>& camera, const VisionOptions& options) {
  if (auto problem = input_problem(photo, calibration, camera, options)) return Unexpected(std::move(*problem));
  if (options.outline == OutlineMode::kCenterline) return find_centerlines(vision::eight_bit(photo));

  OutlinesPx result;
  VisionReport& report = result.report;
  const cv::Mat grey = vision::to_grey(photo);
  auto mask = mid_level_objects_mask(photo, grey, options, report);
  if (!mask) return Unexpected(std::move(mask.error()));
  const Objects found = find_objects(mask->mask);
  report.objects_found = static_cast<int>(found.objects.size());

  // Every object's rings are refined before it is judged: its areas are measured on them, in mm.
  // The objects at once, each on its own, then judged in their order.
  const std::size_t count = found.objects.size();
  std::vector<vision::ObjectRings> rings(count);
  std::vector<vision::RefineTotals> object_totals(count);
  vision::WorkBudget budget(fit_budget(photo.size()));
  VisionOptions unrefined = options;
  unrefined.refine_edges = false;
  vision::for_each_index(count, [&](std::size_t n) {
    if (!budget.exhausted())  // else the stage fails: the rest is not worth refining
    {
      // An object the border policy skips keeps its pixel outline: refined, it would only be measured.
      const bool skipped = options.border == BorderPolicy::kSkip && touches_border(found.objects[n].box, photo.size());
      const VisionOptions& refine = skipped ? unrefined : options;
      rings[n] = vision::object_rings(found.objects[n], grey, mask->mask, camera, refine, object_totals[n], &budget);
    }
  });
  report.fit_evaluations = budget.spent();
  if (budget.exhausted())
    return failure(Kind::kOutlineFailed,
                   "the photo's outlines ask for more model fitting than a " + std::to_string(photo.cols) + "x" +
                       std::to_string(photo.rows) + " px photo is allowed (" + std::to_string(fit_budget(photo.size())) +
                       " evaluations): texture or noise the threshold takes for objects? Try another --threshold, "
                       "or --vision refine_edges=false");
  vision::RefineTotals totals;
  std::vector<Kept> kept;
  for (std::size_t n = 0; n < count; ++n) {
    totals += object_totals[n];
    auto k = keep_object(static_cast<int>(n) + 1, found.objects[n], std::move(rings[n]), photo.size(), calibration,
                         options, report);
    if (!k) return Unexpected(std::move(k.error()));
    if (*k) kept.push_back(std::move(**k));
  }
  std::vector<vision::KeptObject> checked;
  for (const Kept& k : kept) checked.push_back({k.number, *k.outer_contour});
  vision::ThresholdCheck check = vision::threshold_warnings(photo, grey, mask->mask, checked, options,
                                                            options.min_area_mm2 / mm2_per_px2(calibration, photo.size()));
  for (std::string& note : check.notes) report.checks.push_back(std::move(note));
  if (kept.empty()) return failure(Kind::kNoObject, nothing_kept_message(options, report));
  if (auto problem = leave_out_flat_objects(kept, check.flat_objects, options, report)) return Unexpected(std::move(*problem));

  int harris_fallbacks = 0;
  if (options.outline == OutlineMode::kHarris) {
    auto fallbacks = harris_polygons(kept, grey, camera, calibration, options);
    if (!fallbacks) return Unexpected(std::move(fallbacks.error()));
    harris_fallbacks = *fallbacks;
  }

  for (Kept& k : kept) {
    report.holes_found += static_cast<int>(k.shape_px.holes.size());
    result.shapes_ideal_px.push_back(k.shape_px);
    if (camera) {  // back to the photo's pixels for previews
      k.shape_px.outer.points = distort(*camera, k.shape_px.outer.points);
      for (RingPx& hole : k.shape_px.holes) hole.points = distort(*camera, hole.points);
    }
    result.shapes_px.push_back(std::move(k.shape_px));
  }
  add_refinement_notes(totals, mask->mid_level, harris_fallbacks, report);
  return result;
}

}  // namespace scara::compiler
