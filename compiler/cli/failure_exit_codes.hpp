#pragma once
// The documented exit code (robot/exit_codes.hpp) of each compiler stage's failure, in one
// place: the stages return failures that say where and why, the command lines map them here.
#include "compiler/planning/plan.hpp"
#include "compiler/vision/pipeline.hpp"

namespace scara::compiler::cli {

int exit_code(const VisionFailure& failure);
int exit_code(const PlanFailure& failure);

}  // namespace scara::compiler::cli
