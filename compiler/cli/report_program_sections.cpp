// The sections about the program itself: provenance, toolpath, joints, tool speed, timeline and
// quantization error.
#include <algorithm>
#include <cmath>
#include <map>

#include "compiler/cli/program_info.hpp"
#include "compiler/cli/report_sections.hpp"
#include "compiler/cli/report_toolpath.hpp"
#include "base/number_text.hpp"
#include "robot/units.hpp"

namespace scara::compiler::cli {

using scara::concat;
using scara::format_fixed;

namespace {

constexpr const char* kBlue = "#1f4e9c";
constexpr std::size_t kMaxSegmentRows = 400;

std::string code(std::string_view text) { return concat("<code>", html_text(text), "</code>"); }

std::string count(std::size_t n) { return std::to_string(n); }

}  // namespace

std::vector<ChartSpan> pen_down_chart_spans(const robot::SampledProgram& program) {
  std::vector<ChartSpan> spans;
  for (const auto& [t0, t1] : pen_down_spans(program)) spans.push_back({t0, t1});
  return spans;
}

PageSection provenance_section(const formats::Program& program, const robot::RobotDescription* robot,
                               const ReportSources& sources) {
  const auto& h = program.header;
  std::vector<std::vector<std::string>> files = {{"program", code(sources.program.path), code(sources.program.sha256)}};
  const auto add = [&](const char* role, const std::optional<ReportFile>& f) {
    if (f) files.push_back({role, code(f->path), code(f->sha256)});
  };
  add("robot", sources.robot);
  add("against", sources.against);
  add("run log", sources.log);
  add("verify", sources.verify);
  std::string body = concat("<h3>Inputs of this report</h3>\n", html_table({"role", "file", "SHA-256"}, files));
  std::vector<std::vector<std::string>> rows = {
      {"generator", html_text(h.generator)},
      {"photo SHA-256", code(h.photo_sha256)},
      {"robot", concat(html_text(h.robot_name), " ", code(h.robot_fingerprint),
                       robot ? " (the --robot file's fingerprint)" : " (not compared: no --robot)")},
      {"calibration", concat(html_text(h.calibration_model), " ", code(h.calibration_fingerprint))},
      {"period", concat(format_fixed(program.body.period_s * 1000, 3), " ms")},
      {"samples", count(program.body.samples.size())}};
  for (const auto& note : h.notes) rows.push_back({"note", html_text(note)});
  body += concat("<h3>Program header</h3>\n", html_table({"key", "value"}, rows));
  std::vector<std::vector<std::string>> options;
  for (const auto& [key, value] : h.options) options.push_back({code(key), code(value)});
  body += concat("<h3>Every option (", count(options.size()), ")</h3>\n", html_table({"option", "value"}, options));
  body += concat("<details><summary><code>scara-prog info</code></summary><pre>", html_text(program_info_text(program)),
                 "</pre></details>\n");
  return {"provenance", "Provenance", html_section("provenance", "Provenance", body)};
}

PageSection toolpath_section(const formats::Program& program, const ProgramSignals& signals,
                             const robot::RobotDescription* robot) {
  const char* title = "Toolpath in the robot frame";
  if (!robot || signals.tool.empty())
    return {"toolpath", title,
            html_section("toolpath", title, html_missing("The toolpath needs the arm's links: give --robot R.yaml."))};
  std::size_t draws = 0;
  for (const auto& seg : program.body.segments) draws += seg.kind == robot::SegmentKind::draw;
  const auto& s = program.header.summary;
  const std::string body = concat(
      "<p>Forward kinematics of the planned joints, base frame (x right, y up, mm; origin on axis 1). ", count(draws),
      " draw segments, ", format_fixed(s.drawn_length_mm, 1), " mm drawn, ", format_fixed(s.penup_length_mm, 1),
      " mm pen up; smallest radial reach margin on the drawn path ", format_fixed(s.reach_margin_mm, 2),
      " mm. Wheel: zoom, drag: pan, double-click: reset.</p>\n", toolpath_map_svg(program.body, signals, *robot));
  return {"toolpath", title, html_section("toolpath", title, body)};
}

PageSection joints_section(const formats::Program& program, const ProgramSignals& signals,
                           const robot::RobotDescription* robot) {
  const auto spans = pen_down_chart_spans(program.body);
  std::string body =
      concat("<p>Per joint: position, velocity (first difference) and acceleration (second difference, as ",
             code("scara-prog check"), " computes them) against time; pen-down time shaded, the peak |value| circled",
             robot ? ", the robot's limits dashed red." : html_text(". No --robot: limits not drawn."),
             " Wheel: zoom in time, drag: pan, double-click: reset; hover for values.</p>\n");
  const auto& s = program.header.summary;
  for (std::size_t j = 0; j < robot::kJointCount; ++j) {
    const std::string name(robot::kJointNames[j]);
    const std::string unit(robot::joint_display_unit(j));
    const double scale = robot::joint_display_scale(j);
    const auto limit_lines = [&](double lo, double hi) {
      std::vector<ChartLimit> lines;
      if (robot)
        lines = {{concat("min ", format_fixed(lo * scale, 1)), lo * scale},
                 {concat("max ", format_fixed(hi * scale, 1)), hi * scale}};
      return lines;
    };
    const robot::JointLimits limits = robot ? robot->joints[j].limits : robot::JointLimits{};
    body += concat("<h3>", html_text(name), "</h3>\n<p class=\"hint\">peak of the limit (program summary): velocity ",
                   format_fixed(s.peak_velocity_fraction[j] * 100, 1), " %, acceleration ",
                   format_fixed(s.peak_acceleration_fraction[j] * 100, 1), " %</p>\n");
    body += line_chart_svg({concat("joint-", name, "-position"),
                            concat(name, " position"),
                            "s",
                            unit,
                            {{name, kBlue, signals.t_s, signals.position[j], true}},
                            limit_lines(limits.min, limits.max),
                            spans,
                            "pen down"});
    body += line_chart_svg({concat("joint-", name, "-velocity"),
                            concat(name, " velocity"),
                            "s",
                            concat(unit, "/s"),
                            {{concat(name, " velocity"), kBlue, signals.t_velocity_s, signals.velocity[j], true}},
                            limit_lines(-limits.velocity, limits.velocity),
                            spans,
                            "pen down"});
    body += line_chart_svg(
        {concat("joint-", name, "-acceleration"),
         concat(name, " acceleration"),
         "s",
         concat(unit, "/s2"),
         {{concat(name, " acceleration"), kBlue, signals.t_acceleration_s, signals.acceleration[j], true}},
         limit_lines(-limits.acceleration, limits.acceleration),
         spans,
         "pen down"});
  }
  return {"joints", "Joints", html_section("joints", "Joints over time", body)};
}

PageSection tool_speed_section(const formats::Program& program, const ProgramSignals& signals) {
  const char* title = "Tool speed against the feed";
  if (signals.tool_speed_mm_s.empty())
    return {
        "tool-speed", title,
        html_section("tool-speed", title, html_missing("The tool speed needs the arm's links: give --robot R.yaml."))};
  std::vector<ChartLimit> feed;
  std::string feed_text = "no plan.feed option in the program";
  for (const auto& [key, value] : program.header.options) {
    if (key != "plan.feed") continue;
    if (const auto v = parse_decimal(value)) {
      feed.push_back({concat("feed ", value, " mm/s"), *v});
      feed_text = concat("feed (option plan.feed) ", value, " mm/s, dashed");
    }
  }
  double drawn_peak = 0;
  for (std::size_t i = 0; i + 1 < program.body.samples.size(); ++i)
    if (program.body.samples[i].pen_down && program.body.samples[i + 1].pen_down)
      drawn_peak = std::max(drawn_peak, signals.tool_speed_mm_s[i]);
  const std::string body =
      concat("<p>Speed of the tool point in the xy plane between consecutive samples; ", html_text(feed_text),
             "; pen-down time shaded. Peak while drawing: ", format_fixed(drawn_peak, 3), " mm/s.</p>\n",
             line_chart_svg({"tool-speed",
                             "tool speed",
                             "s",
                             "mm/s",
                             {{"tool speed", kBlue, signals.t_velocity_s, signals.tool_speed_mm_s, true}},
                             feed,
                             pen_down_chart_spans(program.body),
                             "pen down"}));
  return {"tool-speed", title, html_section("tool-speed", title, body)};
}

PageSection timeline_section(const formats::Program& program) {
  const double dt = program.body.period_s;
  const std::vector<robot::SegmentKind> kinds = {robot::SegmentKind::draw, robot::SegmentKind::lift,
                                                 robot::SegmentKind::travel, robot::SegmentKind::plunge,
                                                 robot::SegmentKind::approach};
  const std::map<robot::SegmentKind, std::string> colours = {{robot::SegmentKind::draw, "#1f4e9c"},
                                                             {robot::SegmentKind::lift, "#2ca02c"},
                                                             {robot::SegmentKind::travel, "#e08a1e"},
                                                             {robot::SegmentKind::plunge, "#9467bd"},
                                                             {robot::SegmentKind::approach, "#7f7f7f"}};
  std::vector<BarRow> rows;
  std::vector<std::vector<std::string>> totals;
  const double total_s = static_cast<double>(program.body.samples.size()) * dt;  // every sample lasts one period
  for (const auto kind : kinds) {
    BarRow row{std::string(robot::segment_kind_name(kind)), colours.at(kind), {}};
    double seconds = 0;
    for (const auto& seg : program.body.segments) {
      if (seg.kind != kind) continue;
      const double t0 = static_cast<double>(seg.first_sample) * dt;
      row.bars.push_back({t0, t0 + static_cast<double>(seg.sample_count) * dt});
      seconds += static_cast<double>(seg.sample_count) * dt;
    }
    totals.push_back({html_text(row.label), count(row.bars.size()), format_fixed(seconds, 2),
                      format_fixed(total_s > 0 ? 100 * seconds / total_s : 0, 1)});
    rows.push_back(std::move(row));
  }
  std::vector<std::vector<std::string>> segments;
  for (std::size_t i = 0; i < program.body.segments.size() && i < kMaxSegmentRows; ++i) {
    const auto& seg = program.body.segments[i];
    segments.push_back({count(i), html_text(robot::segment_kind_name(seg.kind)),
                        seg.ring >= 0 ? std::to_string(seg.ring) : "",
                        format_fixed(static_cast<double>(seg.first_sample) * dt, 2),
                        format_fixed(static_cast<double>(seg.sample_count) * dt, 3)});
  }
  std::string body = concat("<p>Where the time goes: each segment as a bar at its start time; totals per kind.</p>\n",
                            timeline_svg("timeline", "segments over time", "s", rows, total_s),
                            html_table({"kind", "segments", "time (s)", "share (%)"}, totals, {1, 2, 3}),
                            "<details><summary>every segment</summary>\n",
                            html_table({"#", "kind", "ring", "start (s)", "duration (s)"}, segments, {0, 2, 3, 4}));
  if (program.body.segments.size() > kMaxSegmentRows)
    body += concat("<p class=\"hint\">… and ", count(program.body.segments.size() - kMaxSegmentRows),
                   " more (see <code>scara-prog info</code>)</p>\n");
  body += "</details>\n";
  return {"timeline", "Timeline", html_section("timeline", "Timeline of draw, lift, travel and plunge", body)};
}

PageSection quantization_section(const formats::Program& program, const ProgramSignals& signals) {
  const char* title = "Quantization error";
  if (signals.quantization_error_mm.empty())
    return {
        "quantization", title,
        html_section("quantization", title,
                     html_missing("The quantization error needs the servos' tick conversion: give --robot R.yaml."))};
  double worst = 0, drawn_worst = 0, drawn_sum2 = 0;
  std::size_t drawn = 0;
  for (std::size_t i = 0; i < signals.quantization_error_mm.size(); ++i) {
    const double e = signals.quantization_error_mm[i];
    worst = std::max(worst, e);
    if (!program.body.samples[i].pen_down) continue;
    ++drawn;
    drawn_worst = std::max(drawn_worst, e);
    drawn_sum2 += e * e;
  }
  const double drawn_rms = drawn > 0 ? std::sqrt(drawn_sum2 / static_cast<double>(drawn)) : 0;
  const auto& s = program.header.summary;
  const std::string body = concat(
      "<p>Distance in the xy plane between the tool point of the goal ticks (what the servos are sent) and the "
      "planned tool point, per sample. Over the drawn samples: max ",
      format_fixed(drawn_worst, 4), " mm, rms ", format_fixed(drawn_rms, 4), " mm (the program's summary: max ",
      format_fixed(s.quantization_error_max_mm, 4), " mm, rms ", format_fixed(s.quantization_error_rms_mm, 4),
      " mm); over every sample: max ", format_fixed(worst, 4), " mm.</p>\n",
      line_chart_svg({"quantization",
                      "quantization error",
                      "s",
                      "mm",
                      {{"quantization error", kBlue, signals.t_s, signals.quantization_error_mm, true}},
                      {},
                      pen_down_chart_spans(program.body),
                      "pen down"}));
  return {"quantization", title, html_section("quantization", title, body)};
}

}  // namespace scara::compiler::cli
