#include <cmath>

#include "formats/jprog.hpp"
#include "formats/jprog_syntax.hpp"
#include "base/number_text.hpp"
#include "base/sha256.hpp"
#include "robot/units.hpp"

namespace scara::formats {

std::string JprogError::describe() const {
  std::string text = source;
  if (line > 0) text += concat(":", std::to_string(line));
  return concat(text, ": ", message);
}

std::optional<std::string> header_text_problem(std::string_view key, std::string_view text) {
  if (!jprog::is_utf8(text)) return concat(key, ": not valid UTF-8");
  if (!jprog::is_line_text(text)) return concat(key, ": has a control character (tab, line break, ...) or an edge space");
  constexpr std::size_t kMaxLineBytes = 4096;  // the reader's limit for one line
  if (key.size() + 1 + text.size() > kMaxLineBytes)
    return concat(key, ": longer than ", std::to_string(kMaxLineBytes - key.size() - 1), " bytes");
  return std::nullopt;
}

namespace {

using Failure = Unexpected<JprogError>;

Failure fail(std::string message) { return Unexpected<JprogError>{JprogError{"<program>", 0, std::move(message)}}; }

std::string degrees(double rad) { return format_fixed(robot::rad_to_deg(rad), jprog::kJointDecimals); }

std::optional<std::string> header_problem(const ProgramHeader& h) {
  for (const auto& note : h.notes)
    if (auto e = header_text_problem("note", note)) return e;
  if (h.generator.empty()) return "generator must be one line of text";
  if (auto e = header_text_problem("generator", h.generator)) return e;
  if (!jprog::is_hex64(h.photo_sha256)) return "photo_sha256 must be 64 lowercase hex digits";
  if (h.robot_name.empty()) return "robot_name must be one line of text";
  if (auto e = header_text_problem("robot_name", h.robot_name)) return e;
  if (!jprog::is_hex64(h.robot_fingerprint)) return "robot_fingerprint must be 64 lowercase hex digits";
  if (!jprog::is_word(h.calibration_model)) return "calibration_model must be a word of [a-z0-9_.-]";
  if (!jprog::is_hex64(h.calibration_fingerprint)) return "calibration_fingerprint must be 64 lowercase hex digits";
  for (const auto& [key, value] : h.options) {
    if (!jprog::is_word(key)) return concat("option key \"", key, "\" must be a word of [a-z0-9_.-]");
    if (value.empty()) return concat("option ", key, " needs a one-line value");
    if (auto e = header_text_problem(concat("option ", key), value)) return e;
  }
  const auto& s = h.summary;
  for (double v : {s.duration_s, s.drawn_length_mm, s.penup_length_mm, s.penup_time_s,
                   s.quantization_error_max_mm, s.quantization_error_rms_mm, s.reach_margin_mm})
    if (!std::isfinite(v)) return "summary holds a non-finite value";
  for (std::size_t j = 0; j < robot::kJointCount; ++j)
    if (!std::isfinite(s.peak_velocity_fraction[j]) || !std::isfinite(s.peak_acceleration_fraction[j]))
      return "summary holds a non-finite value";
  if (s.lifts < 0) return "summary lifts is negative";
  return std::nullopt;
}

std::optional<std::string> body_problem(const robot::SampledProgram& body) {
  if (!std::isfinite(body.period_s) || body.period_s <= 0) return "period_s must be finite and positive";
  if (body.clearance && (!std::isfinite(body.clearance->d1_mm) || !(body.clearance->stretch_mm >= 0) ||
                         !std::isfinite(body.clearance->stretch_mm)))
    return "pen_clearance needs a finite d1 and a finite stretch >= 0";
  std::size_t next = 0;
  for (std::size_t i = 0; i < body.segments.size(); ++i) {
    const auto& seg = body.segments[i];
    if (seg.first_sample != next)
      return concat("segment ", std::to_string(i), " does not start where the previous one ends");
    if ((seg.kind == robot::SegmentKind::draw) != (seg.ring >= 0))
      return concat("segment ", std::to_string(i), ": a draw segment needs a ring, others none");
    next += seg.sample_count;
  }
  if (next != body.samples.size()) return "segments do not cover the samples";
  for (std::size_t i = 0; i < body.samples.size(); ++i) {
    const auto& s = body.samples[i];
    if (!std::isfinite(s.t_s))
      return concat("sample ", std::to_string(i), " has a non-finite time");
    for (double q : s.q.as_array())
      if (!std::isfinite(q)) return concat("sample ", std::to_string(i), " has a non-finite joint");
  }
  return std::nullopt;
}

void append_sample(std::string& out, const robot::ProgramSample& s) {
  out += format_fixed(s.t_s, jprog::kTimeDecimals);
  out += s.pen_down ? " 1 " : " 0 ";
  out += format_fixed(s.q.d1_mm, jprog::kJointDecimals);
  for (double rad : {s.q.theta2_rad, s.q.theta3_rad, s.q.theta4_rad}) {
    out += ' ';
    out += degrees(rad);
  }
  for (auto tick : s.goal_tick) {
    out += ' ';
    out += std::to_string(tick);
  }
  for (auto speed : s.moving_speed) {
    out += ' ';
    out += std::to_string(speed);
  }
  out += '\n';
}

}  // namespace

Expected<std::string, JprogError> write_jprog(const Program& program) {
  const auto& h = program.header;
  if (auto problem = header_problem(h)) return fail(*problem);
  if (auto problem = body_problem(program.body)) return fail(*problem);

  std::string out;
  out.reserve(256 + program.body.samples.size() * 96);
  const auto line = [&out](std::string_view key, std::string_view value) {
    out += key;
    if (!value.empty()) {
      out += ' ';
      out += value;
    }
    out += '\n';
  };
  line(jprog::kMagic, std::to_string(kJprogVersion));
  for (const auto& note : h.notes) line("note", note);
  line("generator", h.generator);
  line("photo_sha256", h.photo_sha256);
  line("robot_name", h.robot_name);
  line("robot_fingerprint", h.robot_fingerprint);
  line("calibration_model", h.calibration_model);
  line("calibration_fingerprint", h.calibration_fingerprint);
  for (const auto& [key, value] : h.options) line("option", concat(key, " ", value));
  line("period_s", format_fixed(program.body.period_s, jprog::kTimeDecimals));
  if (const auto& c = program.body.clearance)
    line("pen_clearance", concat("d1_mm ", format_fixed(c->d1_mm, jprog::kSummaryDecimals), " stretch_mm ",
                                 format_fixed(c->stretch_mm, jprog::kSummaryDecimals)));
  line("columns", jprog::kColumns);
  line("units", jprog::kUnits);

  const auto& s = h.summary;
  const auto f = [](double v) { return format_fixed(v, jprog::kSummaryDecimals); };
  const auto four = [&f](const std::array<double, robot::kJointCount>& a) {
    return concat(f(a[0]), " ", f(a[1]), " ", f(a[2]), " ", f(a[3]));
  };
  line("summary", concat("duration_s ", f(s.duration_s)));
  line("summary", concat("drawn_length_mm ", f(s.drawn_length_mm)));
  line("summary", concat("penup_length_mm ", f(s.penup_length_mm)));
  line("summary", concat("penup_time_s ", f(s.penup_time_s)));
  line("summary", concat("lifts ", std::to_string(s.lifts)));
  line("summary", concat("peak_velocity_fraction ", four(s.peak_velocity_fraction)));
  line("summary", concat("peak_acceleration_fraction ", four(s.peak_acceleration_fraction)));
  line("summary", concat("quantization_error_max_mm ", f(s.quantization_error_max_mm)));
  line("summary", concat("quantization_error_rms_mm ", f(s.quantization_error_rms_mm)));
  line("summary", concat("reach_margin_mm ", f(s.reach_margin_mm)));
  line("body", "");

  const auto& body = program.body;
  for (const auto& seg : body.segments) {
    std::string marker(robot::segment_kind_name(seg.kind));
    if (seg.kind == robot::SegmentKind::draw) marker += concat(" ", std::to_string(seg.ring));
    line("segment", marker);
    for (std::size_t i = seg.first_sample; i < seg.first_sample + seg.sample_count; ++i)
      append_sample(out, body.samples[i]);
  }
  const std::string digest = sha256_hex(out);
  line("end", concat(std::to_string(body.samples.size()), " ", digest));
  return out;
}

}  // namespace scara::formats
