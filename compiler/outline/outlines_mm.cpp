// Outlines in px -> robot mm (see outlines_mm.hpp).
#include "compiler/outline/outlines_mm.hpp"

#include <algorithm>
#include <cmath>

#include "compiler/outline/strokes_mm.hpp"
#include "geometry/ring_ops.hpp"
#include "geometry/simplify.hpp"
#include "base/number_text.hpp"

namespace scara::compiler {
namespace {

using geometry::PointMm;
using Kind = VisionFailure::Kind;

double distance_to_chord(PointMm p, PointMm a, PointMm b) {
  const double ex = b.x_mm - a.x_mm, ey = b.y_mm - a.y_mm, len = std::hypot(ex, ey);
  if (len == 0) return std::hypot(p.x_mm - a.x_mm, p.y_mm - a.y_mm);
  return std::abs((p.x_mm - a.x_mm) * ey - (p.y_mm - a.y_mm) * ex) / len;
}

// Douglas-Peucker on points[first..last], both kept.
void keep_far(const std::vector<PointMm>& p, std::size_t first, std::size_t last, double tol, std::vector<bool>& keep) {
  if (last <= first + 1) return;
  double worst = -1;
  std::size_t at = first;
  for (std::size_t i = first + 1; i < last; ++i)
    if (const double d = distance_to_chord(p[i], p[first], p[last]); d > worst) worst = d, at = i;
  if (worst <= tol) return;
  keep[at] = true;
  keep_far(p, first, at, tol, keep);
  keep_far(p, at, last, tol, keep);
}

std::vector<PointMm> simplified(const std::vector<PointMm>& p, bool closed, double tol) {
  if (tol <= 0 || p.size() < 3) return p;
  std::vector<bool> keep(p.size(), false);
  keep.front() = true;
  if (closed) {  // split the loop at its point farthest from the first
    std::size_t far = 0;
    for (std::size_t i = 1; i < p.size(); ++i)
      if (std::hypot(p[i].x_mm - p[0].x_mm, p[i].y_mm - p[0].y_mm) > std::hypot(p[far].x_mm - p[0].x_mm, p[far].y_mm - p[0].y_mm)) far = i;
    keep[far] = true;
    std::vector<PointMm> loop = p;
    loop.push_back(p.front());
    std::vector<bool> keep_loop(loop.size(), false);
    keep_far(loop, 0, far, tol, keep_loop);
    keep_far(loop, far, loop.size() - 1, tol, keep_loop);
    for (std::size_t i = 0; i < p.size(); ++i) keep[i] = keep[i] || keep_loop[i];
  } else {
    keep.back() = true;
    keep_far(p, 0, p.size() - 1, tol, keep);
  }
  std::vector<PointMm> out;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (keep[i]) out.push_back(p[i]);
  return out;
}

// Centerline mode: each stroke in mm, simplified; closed ones that stay rings become shapes.
Expected<ContourResult, VisionFailure> centerlines_to_mm(OutlinesPx outlines, const Calibration& calibration,
                                                         const std::optional<CameraModel>& camera, double tolerance_mm) {
  ContourResult result;
  const auto in_mm = strokes_to_mm(outlines.strokes, calibration, camera);
  for (std::size_t i = 0; i < in_mm.size(); ++i) {
    const StrokePx& px = outlines.strokes[i];
    const auto undistorted = camera ? undistort(*camera, px.points) : px.points;
    for (const PointPx& p : undistorted)
      if (!maps_forward(calibration, p))
        return Unexpected(VisionFailure{Kind::kBadMapping, "stroke " + std::to_string(i + 1) + " maps behind the calibration's horizon",
                                        static_cast<int>(i + 1)});
    std::vector<PointMm> points = simplified(in_mm[i].points, px.closed, tolerance_mm);
    if (px.closed && points.size() >= 3) {
      result.shapes_mm.push_back(geometry::oriented({{points}, {}}));
      result.shapes_px.push_back({{px.points}, {}});
    } else {
      if (px.closed) points.push_back(points.front());  // a loop too small to be a ring: drawn as a path
      result.open_paths_mm.push_back(std::move(points));
      result.open_paths_px.push_back(px.points);
    }
  }
  result.report = std::move(outlines.report);
  result.report.objects_found = static_cast<int>(in_mm.size());
  result.report.notes.push_back(std::to_string(result.open_paths_mm.size()) + " open and " + std::to_string(result.shapes_mm.size()) +
                                " closed strokes, " + std::to_string(outlines.junction_count) + " junctions");
  return result;
}

// A check when outlines lie outside the area the calibration covers, with the farthest distance.
void add_area_check(const Calibration& calibration, ContourResult& result) {
  if (!calibration.area_mm) return;
  double farthest = 0;
  int outside = 0, total = 0;
  const auto visit = [&](const std::vector<PointMm>& points) {
    double d = 0;
    for (const PointMm& p : points) d = std::max(d, distance_outside_area_mm(calibration, p));
    farthest = std::max(farthest, d);
    outside += d > 0;
    ++total;
  };
  for (const geometry::ShapeMm& shape : result.shapes_mm) visit(shape.outer.points);
  for (const auto& path : result.open_paths_mm) visit(path);
  if (outside == 0) return;
  const auto& a = *calibration.area_mm;
  result.report.checks.push_back(
      std::to_string(outside) + " of " + std::to_string(total) + " outlines reach outside the area the calibration covers (x " +
      scara::format_fixed(a[0], 1) + ".." + scara::format_fixed(a[2], 1) + ", y " + scara::format_fixed(a[1], 1) + ".." +
      scara::format_fixed(a[3], 1) + " mm), up to " + scara::format_fixed(farthest, 1) +
      " mm: the mapping extrapolates there; if that part must be accurate, calibrate with marks that cover it");
}

}  // namespace

Expected<ContourResult, VisionFailure> outlines_to_mm(OutlinesPx outlines, const Calibration& calibration,
                                                      const std::optional<CameraModel>& camera,
                                                      double simplify_tolerance_mm) {
  if (outlines.centerlines) {
    auto lines = centerlines_to_mm(std::move(outlines), calibration, camera, simplify_tolerance_mm);
    if (lines) add_area_check(calibration, *lines);
    return lines;
  }
  ContourResult result;
  std::vector<geometry::ShapeMm> shapes_mm;
  for (std::size_t n = 0; n < outlines.shapes_ideal_px.size(); ++n) {
    const ShapePx& ideal = outlines.shapes_ideal_px[n];
    const auto behind = [&] {
      return Unexpected(VisionFailure{Kind::kBadMapping, "outline " + std::to_string(n + 1) + " maps behind the horizon of the calibration's homography",
                                      static_cast<int>(n + 1)});
    };
    geometry::ShapeMm shape;
    auto outer = px_to_mm_in_reach(calibration, ideal.outer.points);
    if (!outer) return behind();
    shape.outer = std::move(*outer);
    for (const RingPx& hole_px : ideal.holes) {
      auto hole = px_to_mm_in_reach(calibration, hole_px.points);
      if (!hole) return behind();
      shape.holes.push_back(std::move(*hole));
    }
    shapes_mm.push_back(geometry::oriented(std::move(shape)));
  }
  result.shapes_px = std::move(outlines.shapes_px);
  result.report = std::move(outlines.report);
  result.shapes_mm = geometry::simplify(shapes_mm, simplify_tolerance_mm);
  add_area_check(calibration, result);
  return result;
}

Expected<ContourResult, VisionFailure> extract_outlines(const cv::Mat& photo, const Calibration& calibration,
                                                        const std::optional<CameraModel>& camera,
                                                        const VisionOptions& options) {
  auto outlines = find_outlines(photo, calibration, camera, options);
  if (!outlines) return Unexpected(std::move(outlines.error()));
  return outlines_to_mm(std::move(*outlines), calibration, camera, options.simplify_tolerance_mm);
}

}  // namespace scara::compiler
