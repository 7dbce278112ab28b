#pragma once
// The ring ordering's costs: the time of the blended pen-up move from one ring's seam candidate
// to another's, as the planner will build it (plan_penup_move with the same heights and limits,
// over the same crossings), either over clear paper (a lower bound) or given the rings drawn
// before it. The clear-paper time and the crossings of each pair of candidates are found once
// and kept, for the pairs of rings asked about only.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <unordered_map>
#include <vector>

#include "compiler/planning/over_drawn.hpp"
#include "compiler/planning/penup_move.hpp"

namespace scara::compiler {

//! Where a ring is entered and left per seam candidate (the same for a closed ring; an open
//! path is left at its other end), d1 at draw z; nothing where out of reach.
struct RingEnds {
  std::vector<std::optional<robot::JointVector>> entry;
  std::vector<std::optional<robot::JointVector>> exit;
};

//! A move to or from an unreachable candidate costs this, s: never chosen over a reachable one.
inline constexpr double kUnreachableMoveCost = 1e9;

class PenUpCosts {
 public:
  //! `lines`: every ring's lines, indexed like `ends`; `margin_mm`: as for travel_crossings.
  PenUpCosts(const robot::RobotDescription& robot, std::vector<RingEnds> ends, std::vector<DrawnLines> lines,
             const PenUpHeights& heights, bool to_ceiling, const MotionLimits& limits, double margin_mm);

  //! The move from ring a's candidate i to ring b's candidate j over clear paper, s.
  double clear(std::size_t a, std::size_t i, std::size_t b, std::size_t j);
  //! The same move when drawn[r] marks the rings drawn before it (a among them), s.
  double after(std::size_t a, std::size_t i, std::size_t b, std::size_t j, const std::vector<bool>& drawn);
  //! Where the move passes near each ring (empty when a candidate is out of reach).
  const std::vector<RingCrossing>& crossings(std::size_t a, std::size_t i, std::size_t b, std::size_t j);

 private:
  double move_time(std::size_t a, std::size_t i, std::size_t b, std::size_t j, const std::optional<OverDrawn>& over) const;

  const robot::RobotDescription& robot_;
  std::vector<RingEnds> ends_;
  DrawnRings rings_;
  PenUpHeights heights_;
  bool to_ceiling_;
  MotionLimits limits_;
  double margin_mm_;
  std::size_t max_candidates_ = 0;
  // Per pair of rings asked about, a block of (exit candidate, entry candidate) times in
  // clear_, NaN until computed.
  std::unordered_map<std::uint64_t, std::size_t> pair_block_;
  std::vector<double> clear_;
  std::unordered_map<std::uint64_t, std::vector<RingCrossing>> crossings_;
};

}  // namespace scara::compiler
