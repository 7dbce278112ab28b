#include "compiler/cli/program_info.hpp"

#include <map>

#include "base/number_text.hpp"

namespace scara::compiler::cli {

using scara::concat;
using scara::format_fixed;

std::string program_info_text(const formats::Program& program) {
  const auto& h = program.header;
  const auto& s = h.summary;
  const auto& body = program.body;
  std::string out;
  const auto row = [&out](std::string_view key, std::string_view value) { out += concat(key, ": ", value, "\n"); };
  for (const auto& note : h.notes) row("note", note);
  row("generator", h.generator);
  row("photo sha256", h.photo_sha256);
  row("robot", concat(h.robot_name, " (fingerprint ", h.robot_fingerprint, ")"));
  row("calibration", concat(h.calibration_model, " (fingerprint ", h.calibration_fingerprint, ")"));
  for (const auto& [key, value] : h.options) row(concat("option ", key), value);
  row("period", concat(format_fixed(body.period_s * 1000, 3), " ms"));
  if (body.clearance)
    row("pen clearance", concat("d1 ", format_fixed(body.clearance->d1_mm, 3), " mm, stretch ",
                                format_fixed(body.clearance->stretch_mm, 3), " mm"));
  row("samples", std::to_string(body.samples.size()));

  std::map<std::string, std::pair<int, double>> by_kind;  // kind -> count, seconds
  int rings = 0;
  for (const auto& seg : body.segments) {
    auto& entry = by_kind[std::string(robot::segment_kind_name(seg.kind))];
    ++entry.first;
    entry.second += static_cast<double>(seg.sample_count) * body.period_s;
    if (seg.kind == robot::SegmentKind::draw) ++rings;
  }
  std::string segments = std::to_string(body.segments.size());
  for (const auto& [kind, entry] : by_kind)
    segments += concat(", ", kind, " ", std::to_string(entry.first), " (", format_fixed(entry.second, 2), " s)");
  row("segments", segments);
  row("rings drawn", std::to_string(rings));
  row("duration", concat(format_fixed(s.duration_s, 3), " s"));
  row("drawn length", concat(format_fixed(s.drawn_length_mm, 2), " mm"));
  row("pen-up length", concat(format_fixed(s.penup_length_mm, 2), " mm"));
  row("pen-up time", concat(format_fixed(s.penup_time_s, 3), " s"));
  row("lifts", std::to_string(s.lifts));
  const auto percent = [](const std::array<double, robot::kJointCount>& f) {
    std::string text;
    for (std::size_t j = 0; j < robot::kJointCount; ++j)
      text += concat(j ? ", " : "", robot::kJointNames[j], " ", format_fixed(f[j] * 100, 1), " %");
    return text;
  };
  row("peak velocity (of limit)", percent(s.peak_velocity_fraction));
  row("peak acceleration (of limit)", percent(s.peak_acceleration_fraction));
  row("quantization error", concat("max ", format_fixed(s.quantization_error_max_mm, 3), " mm, rms ",
                                   format_fixed(s.quantization_error_rms_mm, 3), " mm"));
  row("reach margin", concat(format_fixed(s.reach_margin_mm, 2), " mm"));
  return out;
}

}  // namespace scara::compiler::cli
