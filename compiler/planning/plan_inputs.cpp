#include "compiler/planning/plan_inputs.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "compiler/planning/failure.hpp"
#include "compiler/toolpath/placement.hpp"
#include "base/number_text.hpp"
#include "geometry/offset.hpp"

namespace scara::compiler {
namespace {

using geometry::PointMm;

constexpr std::int64_t kMaxSamples = 2'000'000;  // 5.5 h at 10 ms; no drawing comes near
// The sample count a failure message shows at most (below the largest std::int64_t).
constexpr double kLargestShownCount = 9e18;
// Fewest points of a closed ring and of an open path.
constexpr std::size_t kLeastRingPoints = 3;
constexpr std::size_t kLeastPathPoints = 2;

PlanFailure failure(PlanFailure::Kind kind, std::string message, int ring = -1, int point = -1) {
  return plan_failure(kind, std::move(message), ring, point);
}

// Input rings, numbered: shapes in order, each outer ring then its holes.
std::vector<std::vector<PointMm>> flatten(const std::vector<geometry::ShapeMm>& shapes) {
  std::vector<std::vector<PointMm>> rings;
  for (const geometry::ShapeMm& s : shapes) {
    rings.push_back(s.outer.points);
    for (const geometry::RingMm& h : s.holes) rings.push_back(h.points);
  }
  return rings;
}

std::optional<PlanFailure> check_rings(const std::vector<std::vector<PointMm>>& rings, const std::vector<bool>& open) {
  if (rings.empty()) return failure(PlanFailure::Kind::bad_input, "there is no outline to draw");
  for (std::size_t r = 0; r < rings.size(); ++r) {
    const std::size_t least = open[r] ? kLeastPathPoints : kLeastRingPoints;
    if (rings[r].size() < least)
      return failure(PlanFailure::Kind::bad_input,
                     std::string(open[r] ? "open path" : "ring") + " has " + std::to_string(rings[r].size()) +
                         " points, needs >= " + std::to_string(least),
                     static_cast<int>(r));
    for (std::size_t i = 0; i < rings[r].size(); ++i)
      if (!std::isfinite(rings[r][i].x_mm) || !std::isfinite(rings[r][i].y_mm))
        return failure(PlanFailure::Kind::bad_input, "coordinate is not a finite number", static_cast<int>(r),
                       static_cast<int>(i));
  }
  return std::nullopt;
}

Expected<std::vector<geometry::ShapeMm>, PlanFailure> compensate(const std::vector<geometry::ShapeMm>& shapes, double radius_mm) {
  if (radius_mm == 0) return shapes;
  const geometry::OffsetResult r = geometry::offset(shapes, radius_mm);
  if (!r.vanished.empty()) {
    const geometry::VanishedRing& v = r.vanished.front();
    return Unexpected(failure(PlanFailure::Kind::compensation,
                              "tool-radius compensation of " + scara::format_fixed(radius_mm, 3) + " mm removes shape " +
                                  std::to_string(v.shape) + (v.hole < 0 ? " outer ring" : " hole " + std::to_string(v.hole)) +
                                  ": " + v.reason));
  }
  return r.shapes;
}

}  // namespace

std::optional<PlanFailure> check_plan_options(const PlanOptions& o, const robot::RobotDescription& robot,
                                              const PenHeightsMm& pen) {
  auto bad = [](std::string m) { return failure(PlanFailure::Kind::bad_option, std::move(m)); };
  if (!(o.feed_mm_s > 0) || !std::isfinite(o.feed_mm_s)) return bad("feed must be a positive number of mm/s");
  if (!(o.tol_mm > 0) || !std::isfinite(o.tol_mm)) return bad("tol must be a positive number of mm");
  if (!(o.period_s > 0) || !std::isfinite(o.period_s)) return bad("period must be a positive number of ms");
  if (!(o.scale > 0) || !std::isfinite(o.scale)) return bad("scale must be positive");
  if (!(o.tool_radius_mm >= 0)) return bad("tool radius must be >= 0 mm");
  const robot::JointLimits& d1 = robot.joint(robot::JointId::d1).limits;
  for (auto [name, z] : {std::pair{"draw z", pen.draw_z_mm}, std::pair{"travel z", pen.travel_z_mm}})
    if (!(z >= d1.min && z <= d1.max))
      return bad(std::string(name) + " " + scara::format_fixed(z, 3) + " mm is outside the d1 limits " + scara::format_fixed(d1.min, 3) +
                 ".." + scara::format_fixed(d1.max, 3) + " mm");
  if (!(pen.travel_z_mm > pen.draw_z_mm))
    return bad("travel z " + scara::format_fixed(pen.travel_z_mm, 3) + " mm must be above draw z " + scara::format_fixed(pen.draw_z_mm, 3) + " mm");
  if (!(pen.clearance_mm > 0) || pen.clearance_z_mm() > pen.travel_z_mm)
    return bad("clearance " + scara::format_fixed(pen.clearance_mm, 3) + " mm must be above 0 and at most travel z - draw z = " +
               scara::format_fixed(pen.travel_z_mm - pen.draw_z_mm, 3) + " mm");
  return std::nullopt;
}

Expected<PlacedRings, PlanFailure> place_rings(const std::vector<geometry::ShapeMm>& shapes,
                                               const std::vector<OpenPathMm>& open_paths, const PlanOptions& options) {
  PlacedRings out;
  std::vector<std::vector<PointMm>> input_rings = flatten(shapes);
  out.open.assign(input_rings.size(), false);
  input_rings.insert(input_rings.end(), open_paths.begin(), open_paths.end());
  out.open.resize(input_rings.size(), true);
  if (auto f = check_rings(input_rings, out.open)) return Unexpected(*f);
  if (!open_paths.empty() && options.tool_radius_mm != 0)
    return Unexpected(failure(PlanFailure::Kind::compensation, "tool-radius compensation needs closed outlines; the drawing has " +
                                                                   std::to_string(open_paths.size()) + " open paths"));
  auto compensated = compensate(shapes, options.tool_radius_mm);
  if (!compensated) return Unexpected(compensated.error());
  const Placement placement{.scale = options.scale, .dx_mm = options.place_dx_mm, .dy_mm = options.place_dy_mm,
                            .rot_rad = options.place_rot_rad};
  if (open_paths.empty()) {
    out.points = flatten(place_shapes(*compensated, placement));
  } else {  // open paths have no area: turn about the mean of all points
    out.points = flatten(*compensated);
    out.points.insert(out.points.end(), open_paths.begin(), open_paths.end());
    PointMm centre;
    double count = 0;
    for (const auto& r : out.points)
      for (const PointMm& p : r) centre.x_mm += p.x_mm, centre.y_mm += p.y_mm, ++count;
    centre = {centre.x_mm / count, centre.y_mm / count};
    for (auto& r : out.points)
      for (PointMm& p : r) p = place_point(placement, centre, p);
  }
  if (auto f = check_rings(out.points, out.open)) return Unexpected(*f);
  return out;
}

std::optional<PlanFailure> check_sample_budget(const PlacedRings& rings, const PlanOptions& options) {
  double drawn_mm = 0;
  for (std::size_t r = 0; r < rings.points.size(); ++r) {
    const auto& ring = rings.points[r];
    for (std::size_t i = 0; i + (rings.open[r] ? 1 : 0) < ring.size(); ++i)
      drawn_mm += std::hypot(ring[(i + 1) % ring.size()].x_mm - ring[i].x_mm, ring[(i + 1) % ring.size()].y_mm - ring[i].y_mm);
  }
  const double least_samples = drawn_mm / options.feed_mm_s / options.period_s;
  if (least_samples <= kMaxSamples) return std::nullopt;
  return failure(PlanFailure::Kind::bad_option,
                 "drawing " + scara::format_fixed(drawn_mm, 1) + " mm at feed " + scara::format_fixed(options.feed_mm_s, 3) +
                     " mm/s needs over " + std::to_string(std::min(least_samples, kLargestShownCount)) +
                     " samples; the limit is " + std::to_string(kMaxSamples) + " (raise --feed or --period-ms)");
}

}  // namespace scara::compiler
