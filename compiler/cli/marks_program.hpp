#pragma once
// The marks program: the planner's program drawing every mark of a grid, its header listing
// where each mark's arms cross as forward kinematics of the ticks actually written.
#include <string>
#include <vector>

#include "compiler/calibration/marks_layout.hpp"
#include "compiler/planning/plan.hpp"
#include "formats/program.hpp"
#include "robot/description.hpp"
#include "base/expected.hpp"

namespace scara::compiler {

struct MarksProgram {
  formats::Program program;  //!< header with the mark lines, validated body
  MarkSet marks;             //!< commanded centres
  PlanReport report;         //!< the planner's figures
  std::vector<std::string> left_out;  //!< with skip_unreachable: the marks out of reach, and why
};

struct MarksProgramFailure {
  std::string message;  //!< names the mark when one is the cause: "mark 4,3 (110.000, 202.500) mm: ..."
  int exit_code = 0;    //!< scara::ExitCode
};

//! The planner options of a marks program: stop at every vertex (sharp crosses), input order
//! (serpentine), the rest as scara-cc's defaults.
PlanOptions marks_plan_options();

//! Plans the crosses (one ring per mark, serpentine order) and fills the header. The commanded
//! centre of a mark is the crossing of the two straight lines fitted, weighted by arc length, to
//! the FK of the goal ticks of its pen-down samples on the x arms and on the y arms (the centre
//! third of the short arms left out), so quantization is accounted for as a photo will see it.
//! A mark out of reach fails naming it, or with skip_unreachable is left out (not drawn) and listed.
//! The marks in not_drawn are left out and listed from the start (a cover grid's, marks_cover.hpp).
Expected<MarksProgram, MarksProgramFailure> marks_program(const robot::RobotDescription& robot, const MarkGrid& grid,
                                                         bool skip_unreachable = false,
                                                         const PlanOptions& options = marks_plan_options(),
                                                         const std::vector<LeftOutMark>& not_drawn = {});

//! The commanded centre of one mark from FK of ticks (see marks_program); nothing when either
//! arm has fewer than two samples.
std::optional<geometry::PointMm> commanded_centre(const std::vector<geometry::PointMm>& drawn_mm,
                                                  geometry::PointMm nominal_mm, double mark_mm);

}  // namespace scara::compiler
