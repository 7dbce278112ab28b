#include "compiler/cli/report_page.hpp"

#include "compiler/cli/program_signals.hpp"
#include "base/number_text.hpp"

namespace scara::compiler::cli {

std::string review_report_html(const ReportInputs& in) {
  const auto& program = *in.program;
  const auto signals = program_signals(program.body, in.robot);
  std::vector<PageSection> sections = {provenance_section(program, in.robot, in.sources),
                                       toolpath_section(program, signals, in.robot),
                                       joints_section(program, signals, in.robot),
                                       tool_speed_section(program, signals),
                                       timeline_section(program),
                                       quantization_section(program, signals)};
  if (in.against) sections.push_back(comparison_section(program, *in.against, in.robot));
  if (in.log && in.robot) sections.push_back(run_log_section(program, *in.log, *in.robot));
  if (in.verify) sections.push_back(verify_section(*in.verify, program, signals));
  const auto slash = in.sources.program.path.find_last_of('/');
  const std::string name =
      slash == std::string::npos ? in.sources.program.path : in.sources.program.path.substr(slash + 1);
  return html_page(scara::concat("Review of ", name),
                   scara::concat(program.header.generator, ", robot ", program.header.robot_name, ", ",
                                   scara::format_fixed(program.header.summary.duration_s, 2), " s"),
                   sections);
}

}  // namespace scara::compiler::cli
