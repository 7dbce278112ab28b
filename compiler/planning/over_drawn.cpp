#include "compiler/planning/over_drawn.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <utility>

#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>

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
// The lines' grid: cells at least this wide, mm, and at most this many along a side.
constexpr double kMinCellMm = 2.0;
constexpr double kMaxCellsPerSide = 64;
// The tool path between two coarse points is shorter than this many times their distance (a
// 1/64 piece of a joint-space line): every point of it lies that far from the first at most.
constexpr double kArcPerChord = 2.0;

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

// The cells of d's grid that the box [x0, x1] x [y0, y1] meets (clamped to the grid).
struct CellRange {
  int c0, c1, r0, r1;
};
CellRange cells_of(const DrawnLines& d, double x0, double y0, double x1, double y1) {
  const auto column = [&](double x) { return std::clamp(static_cast<int>(std::floor((x - d.min_x) / d.cell_mm)), 0, d.columns - 1); };
  const auto row = [&](double y) { return std::clamp(static_cast<int>(std::floor((y - d.min_y) / d.cell_mm)), 0, d.rows - 1); };
  return {column(x0), column(x1), row(y0), row(y1)};
}

bool near_lines(const DrawnLines& d, PointMm p, double margin_mm) {
  if (!Box{p.x_mm, p.y_mm, p.x_mm, p.y_mm}.overlaps(d, margin_mm)) return false;
  // An edge within the margin has a point in the box round p, so it is listed in a cell the box meets.
  const CellRange c = cells_of(d, p.x_mm - margin_mm, p.y_mm - margin_mm, p.x_mm + margin_mm, p.y_mm + margin_mm);
  for (int r = c.r0; r <= c.r1; ++r)
    for (int col = c.c0; col <= c.c1; ++col) {
      const auto cell = static_cast<std::size_t>(r * d.columns + col);
      for (std::uint32_t k = d.cell_start[cell]; k < d.cell_start[cell + 1]; ++k) {
        const auto& [a, b] = d.edges[d.cell_edges[k]];
        if (distance_to_segment_mm(a, b, p) <= margin_mm) return true;
      }
    }
  return false;
}

}  // namespace

DrawnLines drawn_lines(const std::vector<PointMm>& points, bool open) {
  DrawnLines d;
  d.min_x = d.max_x = points.front().x_mm;
  d.min_y = d.max_y = points.front().y_mm;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const PointMm a = points[i];
    d.min_x = std::min(d.min_x, a.x_mm), d.max_x = std::max(d.max_x, a.x_mm);
    d.min_y = std::min(d.min_y, a.y_mm), d.max_y = std::max(d.max_y, a.y_mm);
    if (!open || i + 1 < points.size()) d.edges.emplace_back(a, points[(i + 1) % points.size()]);
  }
  const double extent = std::max(d.max_x - d.min_x, d.max_y - d.min_y);
  d.cell_mm = std::max(kMinCellMm, extent / kMaxCellsPerSide);
  d.columns = static_cast<int>(std::floor((d.max_x - d.min_x) / d.cell_mm)) + 1;
  d.rows = static_cast<int>(std::floor((d.max_y - d.min_y) / d.cell_mm)) + 1;
  // Two passes: count the edges per cell, then place them.
  const auto edge_cells = [&](std::size_t e) {
    const auto& [a, b] = d.edges[e];
    return cells_of(d, std::min(a.x_mm, b.x_mm), std::min(a.y_mm, b.y_mm), std::max(a.x_mm, b.x_mm), std::max(a.y_mm, b.y_mm));
  };
  d.cell_start.assign(static_cast<std::size_t>(d.columns * d.rows) + 1, 0);
  for (std::size_t e = 0; e < d.edges.size(); ++e) {
    const CellRange c = edge_cells(e);
    for (int r = c.r0; r <= c.r1; ++r)
      for (int col = c.c0; col <= c.c1; ++col) ++d.cell_start[static_cast<std::size_t>(r * d.columns + col) + 1];
  }
  for (std::size_t c = 1; c < d.cell_start.size(); ++c) d.cell_start[c] += d.cell_start[c - 1];
  d.cell_edges.resize(d.cell_start.back());
  std::vector<std::uint32_t> filled(d.cell_start.begin(), d.cell_start.end() - 1);
  for (std::size_t e = 0; e < d.edges.size(); ++e) {
    const CellRange c = edge_cells(e);
    for (int r = c.r0; r <= c.r1; ++r)
      for (int col = c.c0; col <= c.c1; ++col)
        d.cell_edges[filled[static_cast<std::size_t>(r * d.columns + col)]++] = static_cast<std::uint32_t>(e);
  }
  return d;
}

namespace bg = boost::geometry;
namespace bgi = boost::geometry::index;
using TreePoint = bg::model::point<double, 2, bg::cs::cartesian>;
using TreeBox = bg::model::box<TreePoint>;
using TreeEntry = std::pair<TreeBox, std::size_t>;

// The R-tree's query boxes are widened by this share of their reach (and this much, mm): its
// box test may round the other way than Box::overlaps, which decides.
constexpr double kQueryWidening = 1e-9;

struct DrawnRings::Tree {
  bgi::rtree<TreeEntry, bgi::rstar<16>> rtree;
};

DrawnRings::DrawnRings(std::vector<DrawnLines> lines) : lines_(std::move(lines)), tree_(std::make_unique<Tree>()) {
  std::vector<TreeEntry> entries;
  for (std::size_t r = 0; r < lines_.size(); ++r)
    if (!lines_[r].edges.empty())
      entries.emplace_back(TreeBox{{lines_[r].min_x, lines_[r].min_y}, {lines_[r].max_x, lines_[r].max_y}}, r);
  tree_->rtree = bgi::rtree<TreeEntry, bgi::rstar<16>>(entries.begin(), entries.end());
}

DrawnRings::DrawnRings(DrawnRings&&) noexcept = default;
DrawnRings::~DrawnRings() = default;

std::vector<std::size_t> DrawnRings::boxes_near(PointMm p, double reach_mm) const {
  const double r = reach_mm * (1 + kQueryWidening) + kQueryWidening;
  std::vector<TreeEntry> found;
  tree_->rtree.query(bgi::intersects(TreeBox{{p.x_mm - r, p.y_mm - r}, {p.x_mm + r, p.y_mm + r}}), std::back_inserter(found));
  std::vector<std::size_t> out;
  for (const TreeEntry& e : found) out.push_back(e.second);
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<RingCrossing> travel_crossings(const robot::RobotDescription& robot, const robot::JointVector& q0,
                                           const robot::JointVector& q1, const DrawnRings& rings, std::size_t left,
                                           std::size_t entered, double margin_mm) {
  const std::vector<DrawnLines>& lines = rings.lines();
  // The coarse polyline: the path's length, and a box round the path (every point of it lies
  // within one coarse step's length of the polyline's points) to leave out far rings.
  std::array<PointMm, kCoarseSteps + 1> coarse;
  std::array<double, kCoarseSteps> chord{};
  double length = 0, longest = 0;
  coarse[0] = tool_xy(robot, q0, q1, 0);
  Box box{coarse[0].x_mm, coarse[0].y_mm, coarse[0].x_mm, coarse[0].y_mm};
  for (int i = 1; i <= kCoarseSteps; ++i) {
    const PointMm p = tool_xy(robot, q0, q1, static_cast<double>(i) / kCoarseSteps);
    const PointMm prev = coarse[static_cast<std::size_t>(i - 1)];
    const double step = std::hypot(p.x_mm - prev.x_mm, p.y_mm - prev.y_mm);
    chord[static_cast<std::size_t>(i - 1)] = step;
    length += step, longest = std::max(longest, step);
    box = {std::min(box.min_x, p.x_mm), std::min(box.min_y, p.y_mm), std::max(box.max_x, p.x_mm), std::max(box.max_y, p.y_mm)};
    coarse[static_cast<std::size_t>(i)] = p;
  }
  // Per coarse piece of the path, the rings (their places in `nearby`, the rings near any
  // piece) whose box comes within the margin of it: no sample on the piece is near another.
  // Pieces farther from every ring (the one left too) than the margin: no sample on them is
  // near a ring.
  std::array<std::vector<std::size_t>, kCoarseSteps> local;
  std::array<double, kCoarseSteps> reach{};
  std::vector<std::size_t> nearby;
  for (std::size_t k = 0; k < local.size(); ++k) {
    reach[k] = margin_mm + kArcPerChord * chord[k];
    const Box around{coarse[k].x_mm, coarse[k].y_mm, coarse[k].x_mm, coarse[k].y_mm};
    for (std::size_t r : rings.boxes_near(coarse[k], reach[k]))
      if (r != entered && around.overlaps(lines[r], reach[k])) local[k].push_back(r), nearby.push_back(r);
  }
  std::sort(nearby.begin(), nearby.end());
  nearby.erase(std::unique(nearby.begin(), nearby.end()), nearby.end());
  std::vector<RingCrossing> out;
  if (nearby.empty()) return out;
  std::array<bool, kCoarseSteps> far{};
  for (std::size_t k = 0; k < far.size(); ++k) {
    far[k] = !near_lines(lines[left], coarse[k], reach[k]);
    for (std::size_t r = 0; r < local[k].size() && far[k]; ++r) far[k] = !near_lines(lines[local[k][r]], coarse[k], reach[k]);
    // From rings to their places in `nearby`.
    for (std::size_t& r : local[k]) r = static_cast<std::size_t>(std::lower_bound(nearby.begin(), nearby.end(), r) - nearby.begin());
  }
  const int n = std::clamp(static_cast<int>(std::ceil(kLengthAllowance * length / kOverDrawnStepMm)), kCoarseSteps, kMaxFineSteps);
  std::vector<std::optional<OverDrawn>> part(nearby.size());
  bool departed = false;  // farther than the margin from the ring left, once
  for (int i = 0; i <= n; ++i) {
    const double s = static_cast<double>(i) / n;
    const auto piece = std::min(static_cast<std::size_t>(s * kCoarseSteps), far.size() - 1);
    if (far[piece]) {
      departed = true;
      continue;
    }
    const PointMm p = tool_xy(robot, q0, q1, s);
    if (!departed) {
      departed = !near_lines(lines[left], p, margin_mm);
      continue;
    }
    // Widened by a step on either side: the samples may straddle where the path comes near.
    const double lo = std::max(0.0, s - 1.0 / n), hi = std::min(1.0, s + 1.0 / n);
    for (std::size_t k : local[piece]) {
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
