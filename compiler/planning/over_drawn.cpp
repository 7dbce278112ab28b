#include "compiler/planning/over_drawn.hpp"

#include <algorithm>
#include <cmath>

#include "compiler/planning/draw_path.hpp"
#include "robot/kinematics.hpp"

namespace scara::compiler {
namespace {

using geometry::PointMm;

// Points of the coarse polyline that measures the tool path's length (and bounds it).
constexpr int kCoarseSteps = 64;
// Fine samples per coarse length: the path is longer than the coarse polyline by far less than
// this factor, so the fine samples lie at most a step apart.
constexpr double kLengthAllowance = 1.5;
constexpr int kMaxFineSteps = 1 << 20;

PointMm tool_xy(const robot::RobotDescription& robot, const robot::JointVector& q0, const robot::JointVector& q1,
                double s) {
  auto a = q0.as_array();
  const auto b = q1.as_array();
  for (std::size_t j = 1; j < robot::kJointCount; ++j) a[j] += s * (b[j] - a[j]);
  const robot::ToolPose p = robot::forward_kinematics(robot.links, robot::JointVector::from_array(a));
  return {p.x_mm, p.y_mm};
}

struct Box {
  double min_x, min_y, max_x, max_y;
  bool overlaps(const DrawnLines& d, double margin) const {
    return !d.edges.empty() && d.min_x - margin <= max_x && d.max_x + margin >= min_x && d.min_y - margin <= max_y &&
           d.max_y + margin >= min_y;
  }
};

bool near_lines(const DrawnLines& d, PointMm p, double margin_mm) {
  if (!Box{p.x_mm, p.y_mm, p.x_mm, p.y_mm}.overlaps(d, margin_mm)) return false;
  for (const auto& [a, b] : d.edges)
    if (distance_to_segment_mm(a, b, p) <= margin_mm) return true;
  return false;
}

}  // namespace

DrawnLines drawn_lines(const std::vector<PointMm>& points, bool open) {
  DrawnLines d{{}, points.front().x_mm, points.front().y_mm, points.front().x_mm, points.front().y_mm};
  for (std::size_t i = 0; i < points.size(); ++i) {
    const PointMm a = points[i];
    d.min_x = std::min(d.min_x, a.x_mm), d.max_x = std::max(d.max_x, a.x_mm);
    d.min_y = std::min(d.min_y, a.y_mm), d.max_y = std::max(d.max_y, a.y_mm);
    if (!open || i + 1 < points.size()) d.edges.emplace_back(a, points[(i + 1) % points.size()]);
  }
  return d;
}

std::vector<RingCrossing> travel_crossings(const robot::RobotDescription& robot, const robot::JointVector& q0,
                                           const robot::JointVector& q1, const std::vector<DrawnLines>& lines,
                                           std::size_t left, std::size_t entered, double margin_mm) {
  // The coarse polyline: the path's length, and a box round the path (every point of it lies
  // within one coarse step's length of the polyline's points) to leave out far rings.
  double length = 0, longest = 0;
  PointMm prev = tool_xy(robot, q0, q1, 0);
  Box box{prev.x_mm, prev.y_mm, prev.x_mm, prev.y_mm};
  for (int i = 1; i <= kCoarseSteps; ++i) {
    const PointMm p = tool_xy(robot, q0, q1, static_cast<double>(i) / kCoarseSteps);
    const double step = std::hypot(p.x_mm - prev.x_mm, p.y_mm - prev.y_mm);
    length += step, longest = std::max(longest, step);
    box = {std::min(box.min_x, p.x_mm), std::min(box.min_y, p.y_mm), std::max(box.max_x, p.x_mm), std::max(box.max_y, p.y_mm)};
    prev = p;
  }
  std::vector<std::size_t> nearby;
  for (std::size_t r = 0; r < lines.size(); ++r)
    if (r != entered && box.overlaps(lines[r], margin_mm + longest)) nearby.push_back(r);
  std::vector<RingCrossing> out;
  if (nearby.empty()) return out;
  const int n = std::clamp(static_cast<int>(std::ceil(kLengthAllowance * length / kOverDrawnStepMm)), kCoarseSteps, kMaxFineSteps);
  std::vector<std::optional<OverDrawn>> part(nearby.size());
  bool departed = false;  // farther than the margin from the ring left, once
  for (int i = 0; i <= n; ++i) {
    const double s = static_cast<double>(i) / n;
    const PointMm p = tool_xy(robot, q0, q1, s);
    if (!departed) {
      departed = !near_lines(lines[left], p, margin_mm);
      continue;
    }
    // Widened by a step on either side: the samples may straddle where the path comes near.
    const double lo = std::max(0.0, s - 1.0 / n), hi = std::min(1.0, s + 1.0 / n);
    for (std::size_t k = 0; k < nearby.size(); ++k) {
      if (!near_lines(lines[nearby[k]], p, margin_mm)) continue;
      if (!part[k]) part[k] = OverDrawn{lo, hi};
      part[k]->last = hi;
    }
  }
  for (std::size_t k = 0; k < nearby.size(); ++k)
    if (part[k]) out.push_back({nearby[k], *part[k]});
  return out;
}

std::optional<OverDrawn> over_drawn_part(const std::vector<RingCrossing>& crossings, const std::vector<bool>& drawn) {
  std::optional<OverDrawn> over;
  for (const RingCrossing& c : crossings) {
    if (!drawn[c.ring]) continue;
    if (!over) over = c.part;
    over->first = std::min(over->first, c.part.first);
    over->last = std::max(over->last, c.part.last);
  }
  return over;
}

}  // namespace scara::compiler
