#include "compiler/planning/plan_report_text.hpp"

#include <sstream>

#include "base/number_text.hpp"
#include "robot/units.hpp"

namespace scara::compiler {
namespace {

using scara::format_fixed;

std::string describe_limits_fraction(const std::array<double, robot::kJointCount>& f) {
  std::string s;
  for (std::size_t j = 0; j < robot::kJointCount; ++j) {
    if (j) s.push_back(' ');
    s.append(robot::kJointNames[j]);
    s.push_back('=');
    s.append(format_fixed(f[j], 3));
  }
  return s;
}

}  // namespace

std::string plan_report_text(const PlanResult& result, const PlanOptions& options) {
  const formats::ProgramSummary& s = result.summary;
  const PlanReport& rep = result.report;
  const Toolpath& tp = result.toolpath;
  std::ostringstream t;
  t << "duration_s " << format_fixed(s.duration_s, 3) << "\n"
    << "samples " << result.program.samples.size() << " at " << format_fixed(options.period_s * 1000, 3) << " ms\n"
    << "rings " << tp.rings.size() << "\n"
    << "drawn_length_mm " << format_fixed(s.drawn_length_mm, 3) << "\n"
    << "penup_length_mm " << format_fixed(s.penup_length_mm, 3) << "\n"
    << "penup_time_s " << format_fixed(s.penup_time_s, 3) << " (ordering's estimate, the moves as planned before sampling: input order "
    << format_fixed(rep.penup_time_input_order_s, 3) << ", after ordering " << format_fixed(rep.penup_time_order_estimate_s, 3) << ")\n"
    << "lifts " << s.lifts << " (input order " << rep.lifts_input_order << ")\n"
    << "peak_velocity_fraction " << describe_limits_fraction(s.peak_velocity_fraction) << "\n"
    << "peak_acceleration_fraction " << describe_limits_fraction(s.peak_acceleration_fraction) << "\n"
    << "limit_scale " << format_fixed(rep.limit_scale, 4) << "\n"
    << "quantization_error_mm max " << format_fixed(s.quantization_error_max_mm, 4) << " rms "
    << format_fixed(s.quantization_error_rms_mm, 4) << " (ticks as written; phi-tol "
    << format_fixed(robot::rad_to_deg(options.phi_tolerance_rad), 3) << " deg"
    << (options.phi_tolerance_rad > 0 ? ", quantization-aware ticks" : ", nearest ticks") << ")\n"
    << "quantization_error_nearest_mm max " << format_fixed(rep.quantization_error_max_nearest_mm, 4) << " rms "
    << format_fixed(rep.quantization_error_rms_nearest_mm, 4) << " (without: every goal the nearest tick)\n"
    << "path_error_mm max " << format_fixed(rep.path_error_max_mm, 4) << " rms " << format_fixed(rep.path_error_rms_mm, 4) << "\n"
    << "reach_margin_mm " << format_fixed(s.reach_margin_mm, 3) << "\n";
  for (const ToolpathTravel& tr : tp.travels)
    t << "penup order " << tr.from_order << " to " << tr.to_order << " time_s " << format_fixed(tr.time_s, 3) << " peak_z_mm "
      << format_fixed(tr.peak_z_mm, 3) << (tr.over_drawn ? " over drawn rings" : " clear") << "\n";
  for (const ToolpathRing& r : tp.rings)
    t << "ring " << r.ring << " order " << r.order << " seam " << r.seam_index << " phi_deg " << format_fixed(robot::rad_to_deg(r.phi_rad), 3)
      << " elbow " << (r.elbow == robot::Elbow::positive ? "pos" : "neg") << " margin_mm " << format_fixed(r.margin_mm, 3) << "\n";
  return t.str();
}

}  // namespace scara::compiler
