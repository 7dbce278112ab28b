#pragma once
// The ordered rings as timed motions (the first plunge, per ring its draw runs, a blended pen-up
// move between rings, the last lift), sampled, quantized and checked with robot::check_program;
// re-planned with 2 % less of the limits while a finite difference of the sampled program still
// exceeds one.
#include <optional>
#include <vector>

#include "compiler/planning/pen_heights.hpp"
#include "compiler/planning/sampling.hpp"

namespace scara::compiler {

//! Share of the joint velocity and acceleration limits planned at first.
inline constexpr double kFirstLimitScale = 0.995;

struct PlannedMotions {
  SampledMotions sampled;       //!< passes robot::check_program
  std::vector<Motion> motions;  //!< as sampled
  double limit_scale = kFirstLimitScale;  //!< share of the limits they were planned with
};

//! `over_drawn`: per pen-up move, the part over drawn rings. Fails naming the ring, point or
//! pen-up move (an unreachable seam, a limit broken at the last attempt, a ring drawn in less
//! than one period).
Expected<PlannedMotions, PlanFailure> plan_motions(const robot::RobotDescription& robot, const Toolpath& toolpath,
                                                   const std::vector<std::optional<OverDrawn>>& over_drawn,
                                                   const PenHeightsMm& pen, const PlanOptions& options);

//! The first plunge (from travel z) and the last lift (to the clearance with low travel, else
//! travel z) under `limits`, s: the pen-up time every order shares.
double first_plunge_and_last_lift_s(const PenHeightsMm& pen, const PlanOptions& options, const MotionLimits& limits);

//! A check_program violation as a failure naming the ring and point (drawing) or the pen-up move.
PlanFailure validation_failure(const robot::ProgramViolation& violation, const SampleTrace& trace, std::string message);

}  // namespace scara::compiler
