#pragma once
// Building PlanFailure values inside the planner.
#include <string>

#include "compiler/planning/plan.hpp"

namespace scara::compiler {

inline PlanFailure plan_failure(PlanFailure::Kind kind, std::string message, int ring = -1, int point = -1,
                                geometry::PointMm at = {}) {
  PlanFailure f;
  f.kind = kind;
  f.ring = ring;
  f.point = point;
  f.x_mm = at.x_mm;
  f.y_mm = at.y_mm;
  f.message = std::move(message);
  return f;
}

}  // namespace scara::compiler
