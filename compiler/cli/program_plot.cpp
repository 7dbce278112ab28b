#include "compiler/cli/program_plot.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "compiler/cli/plot_decimate.hpp"
#include "compiler/cli/program_signals.hpp"
#include "base/number_text.hpp"
#include "formats/svg.hpp"
#include "robot/units.hpp"

namespace scara::compiler::cli {

using scara::concat;
using scara::format_fixed;
using formats::SvgPoint;

namespace {

constexpr double kPanelW = 440, kPanelH = 150, kMarginL = 70, kMarginT = 40, kGapX = 90, kGapY = 45;

struct Panel {
  double x0 = 0, y0 = 0;          //!< top-left of the plot area, px
  double t_max = 1;               //!< s
  double v_min = 0, v_max = 1;    //!< value range shown
  SvgPoint at(double t, double v) const {
    return {x0 + t / t_max * kPanelW, y0 + kPanelH - (v - v_min) / (v_max - v_min) * kPanelH};
  }
};

//! At most two points per pixel column (min and max), so long programs stay small.
std::vector<SvgPoint> envelope(const Panel& panel, const std::vector<double>& t, const std::vector<double>& v) {
  std::vector<SvgPoint> out;
  for (std::size_t i : min_max_per_column(t, v, 0, panel.t_max, static_cast<int>(kPanelW))) out.push_back(panel.at(t[i], v[i]));
  return out;
}

void draw_panel(formats::SvgBuilder& svg, const Panel& panel, const std::string& label,
                const std::vector<double>& t, const std::vector<double>& v, const std::vector<double>& limits,
                const std::vector<std::pair<double, double>>& pen_down) {
  for (const auto& [t0, t1] : pen_down)
    svg.rect(panel.at(t0, panel.v_max), (t1 - t0) / panel.t_max * kPanelW, kPanelH, {"none", "#e8f0ff", 1, "", 1});
  svg.rect({panel.x0, panel.y0}, kPanelW, kPanelH, {"#888888", "none", 1, "", 1});
  if (panel.v_min < 0 && panel.v_max > 0) svg.line(panel.at(0, 0), panel.at(panel.t_max, 0), {"#cccccc", "none", 1, "", 1});
  for (double limit : limits)
    svg.line(panel.at(0, limit), panel.at(panel.t_max, limit), {"#d62728", "none", 1, "5 3", 1});
  const auto points = envelope(panel, t, v);
  svg.polyline(points, {"#1f4e9c", "none", 1.2, "", 1});
  svg.text({panel.x0, panel.y0 - 6}, label, 12);
  svg.text({panel.x0 - 4, panel.y0 + 10}, format_fixed(panel.v_max, 1), 10, "#444444", "end");
  svg.text({panel.x0 - 4, panel.y0 + kPanelH}, format_fixed(panel.v_min, 1), 10, "#444444", "end");
  svg.text({panel.x0 + kPanelW, panel.y0 + kPanelH + 14}, concat(format_fixed(panel.t_max, 2), " s"), 10, "#444444", "end");
}

}  // namespace

std::string program_plot_svg(const robot::SampledProgram& program, const robot::RobotDescription* robot,
                             const std::string& title) {
  const double width = kMarginL + 2 * kPanelW + kGapX + 20;
  const double height = kMarginT + 4 * (kPanelH + kGapY);
  formats::SvgBuilder svg(width, height);
  svg.title(title);
  svg.text({kMarginL, 20}, concat(title, robot ? "" : "  (no --robot: limits not drawn)"), 14);

  const double dt = program.period_s;
  const auto signals = program_signals(program, nullptr);
  const auto& t = signals.t_s;
  const auto& tv = signals.t_velocity_s;
  const auto pen_down = pen_down_spans(program);
  const double t_max = std::max(dt, t.empty() ? dt : t.back());

  for (std::size_t j = 0; j < robot::kJointCount; ++j) {
    const double scale = robot::joint_display_scale(j);
    const std::string unit(robot::joint_display_unit(j));
    const auto& q = signals.position[j];
    const auto& v = signals.velocity[j];
    std::vector<double> q_limits, v_limits;
    if (robot) {
      const auto& lim = robot->joints[j].limits;
      q_limits = {lim.min * scale, lim.max * scale};
      v_limits = {-lim.velocity * scale, lim.velocity * scale};
    }
    const auto range = [](const std::vector<double>& values, const std::vector<double>& limits) {
      double lo = 0, hi = 0;
      bool first = true;
      for (const auto* list : {&values, &limits})
        for (double x : *list) {
          lo = first ? x : std::min(lo, x);
          hi = first ? x : std::max(hi, x);
          first = false;
        }
      const double pad = std::max(1e-6, (hi - lo) * 0.05);
      return std::pair{lo - pad, hi + pad};
    };
    const double y0 = kMarginT + static_cast<double>(j) * (kPanelH + kGapY);
    const auto [q_lo, q_hi] = range(q, q_limits);
    const auto [v_lo, v_hi] = range(v, v_limits);
    const std::string name(robot::kJointNames[j]);
    draw_panel(svg, {kMarginL, y0, t_max, q_lo, q_hi}, concat(name, " (", unit, ")"), t, q, q_limits, pen_down);
    draw_panel(svg, {kMarginL + kPanelW + kGapX, y0, t_max, v_lo, v_hi}, concat(name, " velocity (", unit, "/s)"), tv,
               v, v_limits, pen_down);
  }
  return svg.str();
}

}  // namespace scara::compiler::cli
