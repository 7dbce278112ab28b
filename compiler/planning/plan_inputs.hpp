#pragma once
// The planner's inputs checked and prepared: options and pen heights, then the rings to draw in
// mm (tool-radius compensation, placement), numbered as plan.hpp says.
#include <optional>
#include <vector>

#include "compiler/planning/pen_heights.hpp"
#include "compiler/planning/plan.hpp"

namespace scara::compiler {

//! The rings to draw, after compensation and placement, in input order.
struct PlacedRings {
  std::vector<std::vector<geometry::PointMm>> points;
  std::vector<bool> open;  //!< an open path (drawn from one end to the other)
};

//! A failure naming the first option out of its domain (feed, tol, period, scale, tool radius,
//! pen heights against d1's limits and each other).
std::optional<PlanFailure> check_plan_options(const PlanOptions& options, const robot::RobotDescription& robot,
                                              const PenHeightsMm& pen);

//! The rings checked (enough points, finite), compensated and placed, or the failure naming one.
Expected<PlacedRings, PlanFailure> place_rings(const std::vector<geometry::ShapeMm>& shapes,
                                               const std::vector<OpenPathMm>& open_paths, const PlanOptions& options);

//! Drawing at the feed is a lower bound of the duration: a failure when even that needs more
//! samples than a program may hold.
std::optional<PlanFailure> check_sample_budget(const PlacedRings& rings, const PlanOptions& options);

}  // namespace scara::compiler
