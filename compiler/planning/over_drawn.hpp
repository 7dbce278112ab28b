#pragma once
// Whether a pen-up travel passes over rings already drawn, and where.
//
// The tool path of the travel is the forward kinematics of the revolute joints' line q0 -> q1,
// sampled at most about kOverDrawnStepMm apart. It is over a ring where it comes within
// margin_mm of that ring's lines. The ring left counts only once the path has been farther than
// margin_mm from it: the travel starts on it, and leaving it (at any angle) is not crossing it;
// the ring entered is not drawn yet. Each ring near the path gives the first and last line
// parameter (0..1) near it; the part over drawn rings joins those of the rings drawn before.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "compiler/planning/penup_move.hpp"
#include "geometry/polygon.hpp"
#include "robot/description.hpp"

namespace scara::compiler {

inline constexpr double kOverDrawnStepMm = 0.25;
//! Nearer than this (plus the tool radius) to a drawn line counts as over it, mm: a pen's line
//! width with room to spare.
inline constexpr double kOverDrawnMarginMm = 1.0;

//! The edges of a ring (or open path) with their bounding box, for quick rejection, and a grid
//! over the box: the edges whose bounding box meets each cell (cell c's edge indices are
//! cell_edges[cell_start[c] .. cell_start[c + 1]), cells row by row).
struct DrawnLines {
  std::vector<std::pair<geometry::PointMm, geometry::PointMm>> edges;
  double min_x = 0, min_y = 0, max_x = 0, max_y = 0;
  double cell_mm = 1;
  int columns = 0, rows = 0;
  std::vector<std::uint32_t> cell_start;
  std::vector<std::uint32_t> cell_edges;
};

//! The ring's edges: closed (the last point joins the first) unless `open`.
DrawnLines drawn_lines(const std::vector<geometry::PointMm>& points, bool open);

//! Every ring's lines (indexed by ring), with their boxes in an R-tree (Boost.Geometry).
class DrawnRings {
 public:
  explicit DrawnRings(std::vector<DrawnLines> lines);
  DrawnRings(DrawnRings&&) noexcept;
  ~DrawnRings();

  const std::vector<DrawnLines>& lines() const { return lines_; }
  //! The rings with edges whose box comes within `reach_mm` of p (maybe a few more, just
  //! beyond), by ascending ring number.
  std::vector<std::size_t> boxes_near(geometry::PointMm p, double reach_mm) const;

 private:
  struct Tree;
  std::vector<DrawnLines> lines_;
  std::unique_ptr<Tree> tree_;
};

//! The part of a travel near one ring.
struct RingCrossing {
  std::size_t ring = 0;
  OverDrawn part;
};

//! Every ring of `rings` the travel from ring `left` (joints q0) to ring `entered` (joints q1)
//! passes near, by ring number.
std::vector<RingCrossing> travel_crossings(const robot::RobotDescription& robot, const robot::JointVector& q0,
                                           const robot::JointVector& q1, const DrawnRings& rings, std::size_t left,
                                           std::size_t entered, double margin_mm);

//! The part of the travel over the rings `drawn` marks (by ring), or nothing over clear paper.
std::optional<OverDrawn> over_drawn_part(const std::vector<RingCrossing>& crossings, const std::vector<bool>& drawn);

}  // namespace scara::compiler
