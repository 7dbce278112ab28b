#pragma once
// The documented exit code (base/exit_codes.hpp) of each compiler stage's failure, in one
// place: the stages return failures that say where and why, the command lines map them here.
#include <exception>
#include <optional>
#include <string>

#include "compiler/planning/plan.hpp"
#include "compiler/vision/vision_failure.hpp"

namespace scara::compiler::cli {

int exit_code(const VisionFailure& failure);
int exit_code(const PlanFailure& failure);

//! OpenCV's out of memory (its "Insufficient memory" error, or its thread pool's "pthread_create
//! has failed") for scara::out_of_memory: an exit 3 like std::bad_alloc.
std::optional<std::string> opencv_out_of_memory(const std::exception& e);

}  // namespace scara::compiler::cli
