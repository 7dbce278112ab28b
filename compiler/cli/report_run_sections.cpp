// The sections of measurements: a scara-exec run log and a scara-verify error CSV.
#include <algorithm>
#include <cmath>
#include <map>

#include "compiler/cli/report_sections.hpp"
#include "compiler/cli/report_toolpath.hpp"
#include "base/number_text.hpp"
#include "robot/servo_conversion.hpp"
#include "robot/units.hpp"

namespace scara::compiler::cli {

using scara::concat;
using scara::format_fixed;

namespace {

constexpr int kLatenessBins = 60;

std::string count(std::size_t n) { return std::to_string(n); }

}  // namespace

PageSection run_log_section(const formats::Program& program, const std::vector<RunLogRow>& log,
                            const robot::RobotDescription& robot) {
  std::vector<const RunLogRow*> rows;
  for (const auto& r : log)
    if (r.phase == "program") rows.push_back(&r);
  std::string body = concat("<p>scara-exec's log: ", count(log.size()), " cycles, ", count(rows.size()),
                            " of them streaming the program. Commanded: the goal ticks sent; measured: the Present "
                            "Position read back (one servo per cycle, in turn).</p>\n");
  std::vector<std::vector<std::string>> errors;
  for (std::size_t j = 0; j < robot::kJointCount; ++j) {
    const std::string name(robot::kJointNames[j]);
    const std::string unit(robot::joint_display_unit(j));
    const double scale = robot::joint_display_scale(j);
    const auto& joint = robot.joints[j];
    ChartSeries commanded{"commanded", "#1f4e9c", {}, {}, false};
    ChartSeries measured{"measured", "#d9730d", {}, {}, false};
    double worst = 0;
    for (const auto* r : rows) {
      commanded.x.push_back(r->t_s);
      commanded.y.push_back(robot::tick_to_joint(joint, r->goal_tick[j]) * scale);
      if (!r->present_tick[j]) continue;
      measured.x.push_back(r->t_s);
      measured.y.push_back(robot::tick_to_joint(joint, *r->present_tick[j]) * scale);
      if (r->following_error) worst = std::max(worst, std::abs(*r->following_error));
    }
    errors.push_back({html_text(name), concat(format_fixed(worst, 3), " ", unit),
                      concat(format_fixed(joint.limits.following_error * scale, 3), " ", unit)});
    body += line_chart_svg({concat("log-", name),
                            concat(name, ": commanded and measured"),
                            "s",
                            unit,
                            {std::move(commanded), std::move(measured)},
                            {{concat("min ", format_fixed(joint.limits.min * scale, 1)), joint.limits.min * scale},
                             {concat("max ", format_fixed(joint.limits.max * scale, 1)), joint.limits.max * scale}},
                            {},
                            ""});
  }
  body += concat("<h3>Following error</h3>\n",
                 html_table({"joint", "largest |measured - previous goal|", "limit"}, errors, {1, 2}));
  const double period_us = program.body.period_s * 1e6;
  double worst_us = 0;
  std::size_t late = 0;
  for (const auto* r : rows) worst_us = std::max(worst_us, r->lateness_us), late += r->lateness_us > period_us;
  Histogram h{"lateness", "cycles by lateness (how long after its deadline a cycle woke)", "us", 1, {}, {}};
  // Bins over what happened; the one-period line shows only when a cycle came near it.
  h.bin_width = std::max(1.0, std::ceil(worst_us / kLatenessBins));
  h.counts.assign(static_cast<std::size_t>(std::ceil(worst_us / h.bin_width)) + 1, 0);
  for (const auto* r : rows) h.counts[static_cast<std::size_t>(std::max(0.0, r->lateness_us) / h.bin_width)] += 1;
  h.limits.push_back({concat("one period, ", format_fixed(period_us, 0), " us"), period_us});
  body += concat("<h3>Lateness</h3>\n<p>max ", format_fixed(worst_us, 1), " us; ", count(late),
                 " cycles more than one period (", format_fixed(period_us, 0), " us) late.</p>\n", histogram_svg(h));
  return {"run-log", "Run log", html_section("run-log", "Run log: commanded against measured", body)};
}

PageSection verify_section(const std::vector<VerifyRow>& rows, const formats::Program& program,
                           const ProgramSignals& signals) {
  ChartSeries error{"error", "#d62728", {}, {}, true};
  // Position along the whole path: each ring continues where the previous one ended.
  double offset = 0, last_s = 0;
  std::int64_t ring = rows.empty() ? 0 : rows.front().ring;
  std::map<std::int64_t, std::pair<std::size_t, std::pair<double, double>>> per_ring;  // count, max, sum
  for (const auto& r : rows) {
    if (r.ring != ring) offset += last_s, ring = r.ring;
    last_s = r.s_mm;
    error.x.push_back(offset + r.s_mm);
    error.y.push_back(r.error_mm);
    auto& e = per_ring[r.ring];
    ++e.first;
    e.second.first = std::max(e.second.first, r.error_mm);
    e.second.second += r.error_mm;
  }
  std::vector<std::vector<std::string>> table;
  for (const auto& [ring_number, e] : per_ring)
    table.push_back({std::to_string(ring_number), count(e.first), format_fixed(e.second.first, 3),
                     format_fixed(e.second.second / static_cast<double>(e.first), 3)});
  const std::string body = concat(
      "<p>scara-verify's measured error of the drawn line against the intended path, along the path (rings one after "
      "the other), and where: the points as scara-verify gives them (robot base frame, mm) coloured by their "
      "error",
      signals.tool.empty() ? "" : " over the planned drawing", ".</p>\n", verify_map_svg(rows, program.body, signals),
      line_chart_svg(
          {"verify-error", "error along the path", "mm along the path", "mm", {std::move(error)}, {}, {}, ""}),
      html_table({"ring", "points", "max error (mm)", "mean error (mm)"}, table, {0, 1, 2, 3}));
  return {"verify", "Verify", html_section("verify", "Measured error along the path", body)};
}

}  // namespace scara::compiler::cli
