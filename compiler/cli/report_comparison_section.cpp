// The --against section: what `scara-prog diff OLD PROGRAM` finds, as tables and an overlay.
#include <cmath>

#include "compiler/cli/program_diff.hpp"
#include "compiler/cli/report_sections.hpp"
#include "compiler/cli/report_toolpath.hpp"
#include "base/number_text.hpp"

namespace scara::compiler::cli {

using scara::concat;
using scara::format_fixed;

namespace {

constexpr std::size_t kMaxRows = 400;

std::string changes_table(const std::vector<HeaderChange>& changes) {
  std::vector<std::vector<std::string>> rows;
  for (const auto& c : changes) rows.push_back({html_text(c.key), html_text(c.a), html_text(c.b)});
  return html_table({"key", "old (--against)", "this program"}, rows);
}

}  // namespace

PageSection comparison_section(const formats::Program& program, const formats::Program& old,
                               const robot::RobotDescription* robot) {
  const auto d = diff_programs(old, program, robot);
  std::string body =
      "<p>Old: the --against program; new: this one. The facts of <code>scara-prog diff OLD NEW</code>; "
      "paths are compared at equal fractions of their joint-space arc length.</p>\n";
  if (robot && !old.body.samples.empty() && !program.body.samples.empty())
    body += overlay_map_svg(program.body, old.body, *robot);
  else
    body += html_missing("The overlay needs the arm's links: give --robot R.yaml.");
  body += concat("<h3>Changed header keys and options (", std::to_string(d.header.size()),
                 ")</h3>\n");
  body += d.header.empty() ? "<p>none</p>\n" : changes_table(d.header);
  if (!d.summary.empty()) body += concat("<h3>Derived summary</h3>\n", changes_table(d.summary));
  body += concat("<h3>Segment timing</h3>\n<p>duration ", format_fixed(d.duration_a_s, 3), " s &rarr; ",
                 format_fixed(d.duration_b_s, 3), " s (", format_fixed(d.duration_b_s - d.duration_a_s, 3), " s); ",
                 std::to_string(d.segments_a), " &rarr; ",
                 std::to_string(d.segments_b), " segments",
                 d.same_segment_structure ? "" : " (different kinds or order: no per-segment times)", ".</p>\n");
  std::vector<std::vector<std::string>> rows;
  for (std::size_t i = 0; i < d.segment_times.size() && i < kMaxRows; ++i) {
    const auto& c = d.segment_times[i];
    rows.push_back({std::to_string(c.index), html_text(c.label), format_fixed(c.a_s, 3),
                    format_fixed(c.b_s, 3), format_fixed(c.b_s - c.a_s, 3)});
  }
  if (d.same_segment_structure)
    body += rows.empty() ? "<p>every segment takes the same time</p>\n"
                         : html_table({"#", "segment", "old (s)", "new (s)", "change (s)"}, rows, {0, 2, 3, 4});
  if (d.segment_times.size() > kMaxRows)
    body += concat("<p class=\"hint\">… and ", std::to_string(d.segment_times.size() - kMaxRows),
                   " more</p>\n");
  body += concat("<h3><code>scara-prog diff</code></h3>\n<pre>", html_text(diff_text(d, DiffTolerance{})), "</pre>\n");
  return {"against", "Against", html_section("against", "Against the old program", body)};
}

}  // namespace scara::compiler::cli
