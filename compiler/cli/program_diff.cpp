#include "compiler/cli/program_diff.hpp"

#include <algorithm>
#include <cmath>

#include "base/number_text.hpp"
#include "robot/kinematics.hpp"
#include "robot/units.hpp"

namespace scara::compiler::cli {

using scara::concat;
using scara::format_fixed;

namespace {

using robot::kDegPerRad;
constexpr std::size_t kMaxPathPoints = 200000;

void compare(std::vector<HeaderChange>& out, std::string key, const std::string& a, const std::string& b) {
  if (a != b) out.push_back({std::move(key), a, b});
}

std::vector<std::pair<std::string, std::string>> summary_fields(const formats::ProgramSummary& s) {
  const auto f = [](double v) { return format_fixed(v, 6); };
  std::vector<std::pair<std::string, std::string>> out = {
      {"duration_s", f(s.duration_s)},
      {"drawn_length_mm", f(s.drawn_length_mm)},
      {"penup_length_mm", f(s.penup_length_mm)},
      {"penup_time_s", f(s.penup_time_s)},
      {"lifts", std::to_string(s.lifts)}};
  for (std::size_t j = 0; j < robot::kJointCount; ++j) {
    out.push_back({concat("peak_velocity_fraction.", robot::kJointNames[j]), f(s.peak_velocity_fraction[j])});
    out.push_back({concat("peak_acceleration_fraction.", robot::kJointNames[j]), f(s.peak_acceleration_fraction[j])});
  }
  out.push_back({"quantization_error_max_mm", f(s.quantization_error_max_mm)});
  out.push_back({"quantization_error_rms_mm", f(s.quantization_error_rms_mm)});
  out.push_back({"reach_margin_mm", f(s.reach_margin_mm)});
  return out;
}

void compare_header(ProgramDiff& d, const formats::ProgramHeader& a, const formats::ProgramHeader& b,
                    double period_a, double period_b) {
  compare(d.header, "generator", a.generator, b.generator);
  compare(d.header, "photo_sha256", a.photo_sha256, b.photo_sha256);
  compare(d.header, "robot_name", a.robot_name, b.robot_name);
  compare(d.header, "robot_fingerprint", a.robot_fingerprint, b.robot_fingerprint);
  compare(d.header, "calibration_model", a.calibration_model, b.calibration_model);
  compare(d.header, "calibration_fingerprint", a.calibration_fingerprint, b.calibration_fingerprint);
  compare(d.header, "period_s", format_fixed(period_a, 6), format_fixed(period_b, 6));
  const auto find = [](const auto& options, const std::string& key) -> std::string {
    for (const auto& [k, v] : options)
      if (k == key) return v;
    return "(none)";
  };
  for (const auto& [key, value] : a.options) compare(d.header, concat("option ", key), value, find(b.options, key));
  for (const auto& [key, value] : b.options)
    if (find(a.options, key) == "(none)") d.header.push_back({concat("option ", key), "(none)", value});
  const std::size_t notes = std::max(a.notes.size(), b.notes.size());
  for (std::size_t i = 0; i < notes; ++i)
    compare(d.notes, concat("note ", std::to_string(i + 1)),
            i < a.notes.size() ? a.notes[i] : "(none)", i < b.notes.size() ? b.notes[i] : "(none)");
  const auto sa = summary_fields(a.summary);
  const auto sb = summary_fields(b.summary);
  for (std::size_t i = 0; i < sa.size(); ++i) compare(d.summary, concat("summary ", sa[i].first), sa[i].second, sb[i].second);
}

std::string segment_label(const robot::ProgramSegment& seg) {
  std::string label(robot::segment_kind_name(seg.kind));
  if (seg.kind == robot::SegmentKind::draw) label += concat(" ", std::to_string(seg.ring));
  return label;
}

void compare_paths(ProgramDiff& d, const robot::SampledProgram& a, const robot::SampledProgram& b,
                   const robot::RobotDescription* robot) {
  if (a.samples.empty() || b.samples.empty()) return;
  const auto sa = joint_arc_length(a);
  const auto sb = joint_arc_length(b);
  const std::size_t m = std::clamp<std::size_t>(std::max(a.samples.size(), b.samples.size()), 2, kMaxPathPoints);
  d.path_points = m;
  if (robot) d.max_tool_deviation_mm = 0.0;
  for (std::size_t k = 0; k < m; ++k) {
    const double u = static_cast<double>(k) / static_cast<double>(m - 1);
    const auto qa = joints_at_arc_fraction(a, sa, u);
    const auto qb = joints_at_arc_fraction(b, sb, u);
    for (std::size_t j = 0; j < robot::kJointCount; ++j)
      d.max_joint_deviation[j] = std::max(d.max_joint_deviation[j], std::abs(qa.as_array()[j] - qb.as_array()[j]));
    if (robot) {
      const auto pa = robot::forward_kinematics(robot->links, qa);
      const auto pb = robot::forward_kinematics(robot->links, qb);
      const double dev = std::hypot(pa.x_mm - pb.x_mm, pa.y_mm - pb.y_mm, pa.z_mm - pb.z_mm);
      if (dev > *d.max_tool_deviation_mm) {
        d.max_tool_deviation_mm = dev;
        d.max_tool_deviation_at = u;
      }
    }
  }
}

}  // namespace

std::vector<double> joint_arc_length(const robot::SampledProgram& p) {
  std::vector<double> s(p.samples.size(), 0.0);
  for (std::size_t i = 1; i < s.size(); ++i) {
    const auto a = p.samples[i - 1].q.as_array();
    const auto b = p.samples[i].q.as_array();
    double sum = (b[0] - a[0]) * (b[0] - a[0]);
    for (std::size_t j = 1; j < robot::kJointCount; ++j) sum += std::pow((b[j] - a[j]) * kDegPerRad, 2);
    s[i] = s[i - 1] + std::sqrt(sum);
  }
  return s;
}

robot::JointVector joints_at_arc_fraction(const robot::SampledProgram& p, const std::vector<double>& s, double u) {
  const std::size_t n = p.samples.size();
  if (n == 1) return p.samples[0].q;
  double index = 0;
  if (s.back() > 0) {
    const double target = u * s.back();
    const auto it = std::upper_bound(s.begin(), s.end(), target);
    const std::size_t hi = std::min<std::size_t>(n - 1, static_cast<std::size_t>(std::max<long>(1, it - s.begin())));
    const std::size_t lo = hi - 1;
    const double span = s[hi] - s[lo];
    index = static_cast<double>(lo) + (span > 0 ? std::clamp((target - s[lo]) / span, 0.0, 1.0) : 0.0);
  } else {
    index = u * static_cast<double>(n - 1);
  }
  const auto lo = std::min(n - 2, static_cast<std::size_t>(index));
  const double w = index - static_cast<double>(lo);
  const auto a = p.samples[lo].q.as_array();
  const auto b = p.samples[lo + 1].q.as_array();
  std::array<double, robot::kJointCount> q{};
  for (std::size_t j = 0; j < robot::kJointCount; ++j) q[j] = a[j] + w * (b[j] - a[j]);
  return robot::JointVector::from_array(q);
}

ProgramDiff diff_programs(const formats::Program& a, const formats::Program& b, const robot::RobotDescription* robot) {
  ProgramDiff d;
  compare_header(d, a.header, b.header, a.body.period_s, b.body.period_s);
  const auto clearance = [](const robot::SampledProgram& p) {
    return p.clearance ? concat("d1_mm ", format_fixed(p.clearance->d1_mm, 6), " stretch_mm ", format_fixed(p.clearance->stretch_mm, 6))
                       : std::string("(none)");
  };
  compare(d.header, "pen_clearance", clearance(a.body), clearance(b.body));
  const auto duration = [](const robot::SampledProgram& p) { return p.samples.empty() ? 0.0 : p.samples.back().t_s; };
  d.duration_a_s = duration(a.body);
  d.duration_b_s = duration(b.body);
  d.segments_a = a.body.segments.size();
  d.segments_b = b.body.segments.size();
  d.same_segment_structure = d.segments_a == d.segments_b;
  for (std::size_t i = 0; d.same_segment_structure && i < d.segments_a; ++i)
    d.same_segment_structure = segment_label(a.body.segments[i]) == segment_label(b.body.segments[i]);
  if (d.same_segment_structure) {
    for (std::size_t i = 0; i < d.segments_a; ++i) {
      const double ta = static_cast<double>(a.body.segments[i].sample_count) * a.body.period_s;
      const double tb = static_cast<double>(b.body.segments[i].sample_count) * b.body.period_s;
      if (std::abs(ta - tb) > 1e-9) d.segment_times.push_back({i, segment_label(a.body.segments[i]), ta, tb});
    }
  }
  compare_paths(d, a.body, b.body, robot);
  d.samples_a = a.body.samples.size();
  d.samples_b = b.body.samples.size();
  if (d.samples_a == d.samples_b) {
    for (std::size_t i = 0; i < d.samples_a; ++i) {
      d.tick_differences += a.body.samples[i].goal_tick != b.body.samples[i].goal_tick;
      d.speed_differences += a.body.samples[i].moving_speed != b.body.samples[i].moving_speed;
    }
  }
  return d;
}

bool equal_within(const ProgramDiff& d, const DiffTolerance& tol) {
  if (!d.header.empty() || !d.same_segment_structure) return false;
  if (std::abs(d.duration_a_s - d.duration_b_s) > tol.s + 1e-9) return false;
  for (const auto& change : d.segment_times)
    if (std::abs(change.a_s - change.b_s) > tol.s + 1e-9) return false;
  if (d.max_joint_deviation[0] > tol.mm) return false;
  for (std::size_t j = 1; j < robot::kJointCount; ++j)
    if (d.max_joint_deviation[j] * kDegPerRad > tol.deg) return false;
  if (d.max_tool_deviation_mm && *d.max_tool_deviation_mm > tol.mm) return false;
  if (tol.mm == 0 && tol.deg == 0 && (d.tick_differences > 0 || d.speed_differences > 0)) return false;
  return true;
}

std::string diff_text(const ProgramDiff& d, const DiffTolerance& tol) {
  std::string out;
  const auto changes = [&out](std::string_view title, const std::vector<HeaderChange>& list) {
    if (list.empty()) return;
    out += concat(title, ":\n");
    for (const auto& c : list) out += concat("  ", c.key, ": ", c.a, " -> ", c.b, "\n");
  };
  changes("header", d.header);
  changes("notes (not compared)", d.notes);
  changes("summary (derived)", d.summary);
  out += concat("duration: ", format_fixed(d.duration_a_s, 3), " s -> ", format_fixed(d.duration_b_s, 3), " s (",
                format_fixed(d.duration_b_s - d.duration_a_s, 3), " s)\n");
  out += concat("segments: ", std::to_string(d.segments_a), " -> ",
                std::to_string(d.segments_b),
                d.same_segment_structure ? "" : " (different kinds or order)", "\n");
  constexpr std::size_t kShown = 20;
  for (std::size_t i = 0; i < d.segment_times.size() && i < kShown; ++i) {
    const auto& c = d.segment_times[i];
    out += concat("  segment ", std::to_string(c.index), " ", c.label, ": ",
                  format_fixed(c.a_s, 3), " s -> ", format_fixed(c.b_s, 3), " s (", format_fixed(c.b_s - c.a_s, 3), " s)\n");
  }
  if (d.segment_times.size() > kShown)
    out += concat("  … and ", std::to_string(d.segment_times.size() - kShown), " more\n");
  out += concat("path (", std::to_string(d.path_points),
                " points at equal fractions of the joint-space arc length):\n  max joint deviation: d1 ",
                format_fixed(d.max_joint_deviation[0], 4), " mm");
  for (std::size_t j = 1; j < robot::kJointCount; ++j)
    out += concat(", ", robot::kJointNames[j], " ", format_fixed(d.max_joint_deviation[j] * kDegPerRad, 4), " deg");
  out += "\n";
  if (d.max_tool_deviation_mm)
    out += concat("  max tool deviation: ", format_fixed(*d.max_tool_deviation_mm, 4), " mm at ",
                  format_fixed(d.max_tool_deviation_at * 100, 1), " % of the path\n");
  else
    out += "  max tool deviation: not computed (give --robot)\n";
  out += concat("samples: ", std::to_string(d.samples_a), " -> ",
                std::to_string(d.samples_b));
  if (d.samples_a == d.samples_b)
    out += concat("; goal ticks differ in ", std::to_string(d.tick_differences),
                  ", Moving Speeds in ", std::to_string(d.speed_differences));
  out += concat("\n", equal_within(d, tol) ? "equal" : "different", " (tolerance ", format_fixed(tol.mm, 4), " mm, ",
                format_fixed(tol.deg, 4), " deg, ", format_fixed(tol.s, 4), " s)\n");
  return out;
}

}  // namespace scara::compiler::cli
