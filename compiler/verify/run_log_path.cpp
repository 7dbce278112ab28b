#include "compiler/verify/run_log_path.hpp"

#include <algorithm>
#include <array>
#include <optional>

#include "base/number_text.hpp"
#include "robot/kinematics.hpp"
#include "robot/servo_conversion.hpp"

namespace scara::compiler::verify {
namespace {

constexpr std::string_view kHeader =
    "phase,sample,t_s,lateness_us,goal_d1,goal_theta2,goal_theta3,goal_theta4,"
    "present_d1,present_theta2,present_theta3,present_theta4,following_error,bus_bytes";

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    out.push_back(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    if (comma == std::string_view::npos) return out;
    start = comma + 1;
  }
}

struct Row {
  std::size_t sample = 0;
  double t_s = 0;
};

struct Reading {
  double t_s = 0;
  double value = 0;  // joint units
};

// Linear interpolation in time between a joint's own readings; nothing outside them.
std::optional<double> at_time(const std::vector<Reading>& r, double t) {
  if (r.empty() || t < r.front().t_s || t > r.back().t_s) return std::nullopt;
  const auto after = std::lower_bound(r.begin(), r.end(), t, [](const Reading& a, double v) { return a.t_s < v; });
  if (after->t_s == t || after == r.begin()) return after->value;
  const auto before = after - 1;
  const double f = (t - before->t_s) / (after->t_s - before->t_s);
  return before->value + f * (after->value - before->value);
}

}  // namespace

Expected<LoggedPath, LogFailure> logged_path(std::string_view text, const std::string& source,
                                             const robot::RobotDescription& robot,
                                             const robot::SampledProgram& program) {
  auto fail = [&](LogFailure::Kind kind, int line, const std::string& why) {
    return Unexpected(LogFailure{kind, source + ":" + std::to_string(line) + ": " + why});
  };
  std::vector<Row> rows;
  std::array<std::vector<Reading>, robot::kJointCount> readings;
  int line_number = 0;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t end = text.find('\n', pos);
    std::string_view line = text.substr(pos, end == std::string_view::npos ? std::string_view::npos : end - pos);
    pos = end == std::string_view::npos ? text.size() : end + 1;
    ++line_number;
    if (line_number == 1) {
      if (line != kHeader) return fail(LogFailure::Kind::kMalformed, 1, "not a scara-exec log (expected the header " + std::string(kHeader) + ")");
      continue;
    }
    if (line.empty()) continue;
    const auto f = split(line);
    if (f.size() != 14) return fail(LogFailure::Kind::kMalformed, line_number, "expected 14 fields, found " + std::to_string(f.size()));
    if (f[0] != "program") continue;
    const auto sample = scara::parse_int(f[1], 0, 1LL << 40);
    const auto t = scara::parse_fixed(f[2], 3);
    if (!sample || !t) return fail(LogFailure::Kind::kMalformed, line_number, "bad sample or t_s");
    if (*sample >= static_cast<std::int64_t>(program.samples.size()))
      return fail(LogFailure::Kind::kOtherProgram, line_number,
                  scara::concat("sample ", f[1], " is past the program's end (", std::to_string(program.samples.size()),
                                  " samples): the log of another program"));
    const robot::ProgramSample& s = program.samples[static_cast<std::size_t>(*sample)];
    for (std::size_t k = 0; k < robot::kJointCount; ++k) {
      const auto goal = scara::parse_int(f[4 + k], -(1LL << 40), 1LL << 40);
      if (!goal) return fail(LogFailure::Kind::kMalformed, line_number, "bad goal tick");
      if (*goal != s.goal_tick[k])
        return fail(LogFailure::Kind::kOtherProgram, line_number,
                    scara::concat("the logged goal of ", robot::kJointNames[k], " at sample ", f[1], " is ", f[4 + k],
                                    ", the program's is ", std::to_string(s.goal_tick[k]), ": the log of another program"));
      if (f[8 + k].empty()) continue;
      const auto present = scara::parse_int(f[8 + k], -(1LL << 40), 1LL << 40);
      if (!present) return fail(LogFailure::Kind::kMalformed, line_number, "bad present tick");
      const double value = robot::tick_to_joint(robot.joints[k], *present);
      if (!readings[k].empty() && *t < readings[k].back().t_s)
        return fail(LogFailure::Kind::kMalformed, line_number, "t_s decreases");
      // A sample sent again while the timeline waited: its latest reading stands for it.
      if (!readings[k].empty() && *t == readings[k].back().t_s) readings[k].back().value = value;
      else readings[k].push_back({*t, value});
    }
    rows.push_back({static_cast<std::size_t>(*sample), *t});
  }
  if (line_number == 0) return fail(LogFailure::Kind::kMalformed, 0, "empty file");

  LoggedPath out;
  out.program_rows = rows.size();
  PathMm current;
  auto flush = [&] {
    if (current.points.size() >= 2) out.paths.push_back(std::move(current));
    current = {};
  };
  for (const Row& row : rows) {
    out.last_sample = std::max(out.last_sample, row.sample);
    if (!program.samples[row.sample].pen_down) {
      flush();
      continue;
    }
    std::array<double, robot::kJointCount> q{};
    bool known = true;
    for (std::size_t k = 0; k < robot::kJointCount && known; ++k) {
      const auto v = at_time(readings[k], row.t_s);
      if (v) q[k] = *v;
      else known = false;
    }
    if (!known) {
      flush();
      continue;
    }
    const robot::ToolPose pose = robot::forward_kinematics(robot.links, robot::JointVector::from_array(q));
    current.points.push_back({pose.x_mm, pose.y_mm});
  }
  flush();
  if (out.paths.empty())
    return Unexpected(LogFailure{LogFailure::Kind::kNothingMeasured,
                                 source + ": no pen-down cycle with every joint read before and after it"});
  return out;
}

}  // namespace scara::compiler::verify
