#include "compiler/planning/penup_costs.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace scara::compiler {

PenUpCosts::PenUpCosts(const robot::RobotDescription& robot, std::vector<RingEnds> ends, std::vector<DrawnLines> lines,
                       const PenUpHeights& heights, bool to_ceiling, const MotionLimits& limits, double margin_mm)
    : robot_(robot), ends_(std::move(ends)), rings_(std::move(lines)), heights_(heights), to_ceiling_(to_ceiling),
      limits_(limits), margin_mm_(margin_mm) {
  for (const RingEnds& e : ends_) max_candidates_ = std::max(max_candidates_, e.entry.size());
}

double PenUpCosts::move_time(std::size_t a, std::size_t i, std::size_t b, std::size_t j,
                             const std::optional<OverDrawn>& over) const {
  const auto& q0 = ends_[a].exit[i];
  const auto& q1 = ends_[b].entry[j];
  if (!q0 || !q1) return kUnreachableMoveCost;
  return plan_penup_move(*q0, *q1, heights_, over, to_ceiling_, limits_).duration_s;
}

double PenUpCosts::clear(std::size_t a, std::size_t i, std::size_t b, std::size_t j) {
  const std::size_t entries = ends_[b].entry.size();
  const auto [block, added] = pair_block_.try_emplace(static_cast<std::uint64_t>(a * ends_.size() + b), clear_.size());
  if (added) clear_.resize(clear_.size() + ends_[a].exit.size() * entries, std::numeric_limits<double>::quiet_NaN());
  double& kept = clear_[block->second + i * entries + j];
  if (std::isnan(kept)) kept = move_time(a, i, b, j, std::nullopt);
  return kept;
}

double PenUpCosts::after(std::size_t a, std::size_t i, std::size_t b, std::size_t j, const std::vector<bool>& drawn) {
  const std::optional<OverDrawn> over = over_drawn_part(crossings(a, i, b, j), drawn);
  return over ? move_time(a, i, b, j, over) : clear(a, i, b, j);
}

const std::vector<RingCrossing>& PenUpCosts::crossings(std::size_t a, std::size_t i, std::size_t b, std::size_t j) {
  const std::size_t n = ends_.size(), c = max_candidates_;
  const auto key = static_cast<std::uint64_t>(((a * c + i) * n + b) * c + j);
  auto it = crossings_.find(key);
  if (it != crossings_.end()) return it->second;
  std::vector<RingCrossing> found;
  const auto& q0 = ends_[a].exit[i];
  const auto& q1 = ends_[b].entry[j];
  if (q0 && q1) found = travel_crossings(robot_, *q0, *q1, rings_, a, b, margin_mm_);
  return crossings_.emplace(key, std::move(found)).first->second;
}

}  // namespace scara::compiler
