#include "compiler/planning/plan.hpp"

#include "compiler/planning/pen_heights.hpp"
#include "compiler/planning/plan_inputs.hpp"
#include "compiler/planning/plan_motions.hpp"
#include "compiler/planning/plan_order.hpp"
#include "compiler/planning/program_figures.hpp"
#include "compiler/planning/tick_choice.hpp"
#include "robot/program_check.hpp"

namespace scara::compiler {
namespace {

// The pen-up moves as planned, for the toolpath and the report.
std::vector<ToolpathTravel> planned_travels(const std::vector<Motion>& motions, const Toolpath& tp,
                                            const std::vector<std::optional<OverDrawn>>& over_drawn) {
  std::vector<ToolpathTravel> travels;
  for (const Motion& m : motions) {
    if (!m.penup) continue;
    const std::size_t k = travels.size();
    const ToolpathRing& left = tp.rings[k];
    travels.push_back({.from_order = static_cast<int>(k), .to_order = static_cast<int>(k + 1),
                       .from = left.open ? left.points.back() : left.points[0],
                       .to = tp.rings[k + 1].points[0], .time_s = m.duration_s, .peak_z_mm = m.penup->peak_z_mm,
                       .over_drawn = over_drawn[k].has_value()});
  }
  return travels;
}

PlanReport plan_report(const ProgramFigures& fig, const OrderedRings& ordered, double shared_penup_s, double limit_scale) {
  PlanReport rep;
  // Pen-up time as planned at the first attempt's limits: the first plunge, the moves, the last lift.
  rep.penup_time_input_order_s = shared_penup_s + ordered.input_order_penup_s;
  rep.penup_time_order_estimate_s = shared_penup_s + ordered.penup_s;
  rep.penup_time_s = fig.summary.penup_time_s;
  rep.lifts_input_order = static_cast<int>(ordered.toolpath.rings.size());
  rep.lifts = fig.summary.lifts;
  rep.quantization_error_max_mm = fig.summary.quantization_error_max_mm;
  rep.quantization_error_rms_mm = fig.summary.quantization_error_rms_mm;
  rep.quantization_error_max_nearest_mm = fig.nearest_max_mm;
  rep.quantization_error_rms_nearest_mm = fig.nearest_rms_mm;
  rep.path_error_max_mm = fig.path_error_max_mm;
  rep.path_error_rms_mm = fig.path_error_rms_mm;
  rep.limit_scale = limit_scale;
  return rep;
}

}  // namespace

Expected<PlanResult, PlanFailure> plan_program(const robot::RobotDescription& robot,
                                               const std::vector<geometry::ShapeMm>& shapes, const PlanOptions& options) {
  return plan_program(robot, shapes, {}, options);
}

Expected<PlanResult, PlanFailure> plan_program(const robot::RobotDescription& robot,
                                               const std::vector<geometry::ShapeMm>& shapes,
                                               const std::vector<OpenPathMm>& open_paths, const PlanOptions& options) {
  const PenHeightsMm pen = resolve_pen_heights(options, robot);
  if (auto f = check_plan_options(options, robot, pen)) return Unexpected(*f);
  auto placed = place_rings(shapes, open_paths, options);
  if (!placed) return Unexpected(placed.error());
  const MotionLimits first_limits = scaled_limits(robot, kFirstLimitScale);
  auto ordered = order_rings(robot, *placed, pen, options, first_limits);
  if (!ordered) return Unexpected(ordered.error());
  if (auto f = check_sample_budget(*placed, options)) return Unexpected(*f);
  auto planned = plan_motions(robot, ordered->toolpath, ordered->over_drawn, pen, options);
  if (!planned) return Unexpected(planned.error());
  SampledMotions& sampled = planned->sampled;
  // Quantization-aware ticks (--phi-tol): pen-down goals may take the other neighbouring tick;
  // the program is checked again as it will be written.
  if (options.phi_tolerance_rad > 0) {
    choose_draw_ticks(robot, sampled.program, options.phi_tolerance_rad);
    if (const auto violation = robot::check_program(robot, sampled.program))
      return Unexpected(validation_failure(*violation, sampled.trace[violation->sample],
                                           "the quantization-aware ticks break a limit"));
  }
  const RingPolylines polylines{placed->points, placed->open};
  if (auto f = check_path_error(robot, sampled, polylines, options.tol_mm)) return Unexpected(*f);

  const ProgramFigures fig = measure_program(robot, sampled, polylines);
  PlanResult result;
  result.toolpath = std::move(ordered->toolpath);
  result.toolpath.travels = planned_travels(planned->motions, result.toolpath, ordered->over_drawn);
  result.report = plan_report(fig, *ordered, first_plunge_and_last_lift_s(pen, options, first_limits), planned->limit_scale);
  result.program = std::move(sampled.program);
  result.summary = fig.summary;
  return result;
}

}  // namespace scara::compiler
