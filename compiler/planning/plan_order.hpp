#pragma once
// Per ring its orientation and elbow (ring_pose) and seam candidates, then the drawing order
// and seams (toolpath/ordering on the pen-up moves' time, planning/penup_costs), as the
// toolpath's rings with where each pen-up move between them passes over drawn rings.
#include <optional>
#include <vector>

#include "compiler/planning/penup_move.hpp"
#include "compiler/planning/plan_inputs.hpp"

namespace scara::compiler {

struct OrderedRings {
  Toolpath toolpath;  //!< rings in drawing order (no travels yet), draw and travel z
  std::vector<std::optional<OverDrawn>> over_drawn;  //!< per pen-up move: the part over drawn rings
  double input_order_penup_s = 0;  //!< the pen-up moves' planned time in input order (first seams)
  double penup_s = 0;              //!< the same in the chosen order
};

//! `limits`: those the moves will be planned with at first. Fails naming a ring no pose reaches.
Expected<OrderedRings, PlanFailure> order_rings(const robot::RobotDescription& robot, const PlacedRings& rings,
                                                const PenHeightsMm& pen, const PlanOptions& options,
                                                const MotionLimits& limits);

}  // namespace scara::compiler
