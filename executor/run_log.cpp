#include "executor/run_log.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "robot/kinematics.hpp"
#include "robot/servo_conversion.hpp"
#include "robot/units.hpp"

namespace scara::executor {

LatenessStats lateness_stats(std::vector<double> values_us) {
  LatenessStats s;
  if (values_us.empty()) return s;
  std::sort(values_us.begin(), values_us.end());
  auto rank = [&](double p) {
    const auto r = static_cast<std::size_t>(std::ceil(p * static_cast<double>(values_us.size())));
    return values_us[std::clamp<std::size_t>(r, 1, values_us.size()) - 1];
  };
  s.p50_us = rank(0.50);
  s.p99_us = rank(0.99);
  s.max_us = values_us.back();
  return s;
}

std::string format_summary(const robot::RobotDescription& robot, const RunSummary& summary) {
  std::string out;
  char line[200];
  std::snprintf(line, sizeof line, "lateness over %zu cycles: p50 %.0f us, p99 %.0f us, max %.0f us; %zu cycles over one period late\n",
                summary.cycles, summary.lateness.p50_us, summary.lateness.p99_us, summary.lateness.max_us, summary.late_cycles);
  out += line;
  for (std::size_t k = 0; k < robot::kJointCount; ++k) {
    const bool prismatic = robot.joints[k].type == robot::JointType::prismatic;
    const double value = summary.max_following_error[k] * (prismatic ? 1.0 : robot::kDegPerRad);
    std::snprintf(line, sizeof line, "max following error %-6s %.3f %s (%.3f mm at the tool)\n",
                  std::string(robot::kJointNames[k]).c_str(), value, prismatic ? "mm" : "deg",
                  summary.max_following_error_tool_mm[k]);
    out += line;
  }
  std::snprintf(line, sizeof line, "bus bytes per cycle: mean %.1f, max %zu\n", summary.mean_bus_bytes, summary.max_bus_bytes);
  out += line;
  return out;
}

std::string format_stalls(const StallStats& stalls) {
  if (stalls.host_stalls == 0 && stalls.bus_silences == 0) return "stalls: none\n";
  char line[200];
  std::snprintf(line, sizeof line,
                "stalls ridden through: host %zu (longest %.1f ms, the run ended %.1f ms later than planned), "
                "bus silent %zu (longest %.1f ms)\n",
                stalls.host_stalls, stalls.longest_host_stall_s * 1e3, stalls.timeline_shift_s * 1e3, stalls.bus_silences,
                stalls.longest_bus_silence_s * 1e3);
  return line;
}

RunLog::RunLog(const robot::RobotDescription& robot, std::FILE* csv, double period_s)
    : robot_(robot), csv_(csv), period_s_(period_s) {
  if (csv_) {
    std::fprintf(csv_, "phase,sample,t_s,lateness_us,goal_d1,goal_theta2,goal_theta3,goal_theta4,"
                       "present_d1,present_theta2,present_theta3,present_theta4,following_error,bus_bytes\n");
    check_written(rows_++);
  }
}

void RunLog::check_written(std::size_t row) {
  if (std::fflush(csv_) == 0 && !std::ferror(csv_)) return;
  write_failure_ = "row " + std::to_string(row) + ": " + std::strerror(errno);
  csv_ = nullptr;
}

void RunLog::on_cycle(const CycleRecord& r) {
  if (csv_) {
    std::fprintf(csv_, "%s,%zu,%.3f,%.1f,%d,%d,%d,%d", phase_.c_str(), r.sample, r.t_s, r.lateness_us, r.goal_tick[0],
                 r.goal_tick[1], r.goal_tick[2], r.goal_tick[3]);
    for (std::size_t k = 0; k < robot::kJointCount; ++k) {
      if (r.present[k]) std::fprintf(csv_, ",%d", *r.present[k]);
      else std::fputs(",", csv_);
    }
    if (r.read_joint) {
      const bool prismatic = robot_.joints[*r.read_joint].type == robot::JointType::prismatic;
      std::fprintf(csv_, ",%.4f", r.following_error * (prismatic ? 1.0 : robot::kDegPerRad));
    } else {
      std::fputs(",", csv_);
    }
    std::fprintf(csv_, ",%zu\n", r.bus_bytes);
    check_written(rows_++);
  }
  if (phase_ != "program") return;
  ++summary_.cycles;
  lateness_us_.push_back(r.lateness_us);
  if (r.lateness_us > period_s_ * 1e6) ++summary_.late_cycles;
  summary_.max_bus_bytes = std::max(summary_.max_bus_bytes, r.bus_bytes);
  bus_bytes_total_ += static_cast<double>(r.bus_bytes);
  for (std::size_t k = 0; k < robot::kJointCount; ++k) {
    if (!r.present[k]) continue;
    const double error = r.joint_following_error[k];
    summary_.max_following_error[k] = std::max(summary_.max_following_error[k], error);
    std::array<double, robot::kJointCount> q{};
    for (std::size_t j = 0; j < robot::kJointCount; ++j) q[j] = robot::tick_to_joint(robot_.joints[j], r.goal_tick[j]);
    const robot::ToolPose at_goal = robot::forward_kinematics(robot_.links, robot::JointVector::from_array(q));
    q[k] += error;
    const robot::ToolPose displaced = robot::forward_kinematics(robot_.links, robot::JointVector::from_array(q));
    const double mm = std::hypot(displaced.x_mm - at_goal.x_mm, displaced.y_mm - at_goal.y_mm, displaced.z_mm - at_goal.z_mm);
    summary_.max_following_error_tool_mm[k] = std::max(summary_.max_following_error_tool_mm[k], mm);
  }
}

RunSummary RunLog::summary() const {
  RunSummary s = summary_;
  s.lateness = lateness_stats(lateness_us_);
  s.mean_bus_bytes = s.cycles ? bus_bytes_total_ / static_cast<double>(s.cycles) : 0;
  return s;
}

ProgressDisplay::ProgressDisplay(std::FILE* out, bool terminal, std::size_t first_sample, std::size_t sample_count,
                                 double period_s)
    : out_(out), terminal_(terminal), first_(first_sample), count_(sample_count), period_s_(period_s) {}

void ProgressDisplay::on_cycle(const CycleRecord& r) {
  if (failed_) return;
  ++cycles_;
  const std::size_t done = r.sample + 1 - first_;
  const double elapsed = static_cast<double>(done) * period_s_;
  const double left = static_cast<double>(count_ - std::min(done, count_)) * period_s_;
  if (terminal_) {
    if (cycles_ % 10 != 0 && done != count_) return;
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(kWidth * static_cast<double>(done) / static_cast<double>(count_));
    std::fprintf(out_, "\r[%.*s%*s] %zu/%zu  %.1f s elapsed, %.1f s left ", filled,
                 "##############################", kWidth - filled, "", r.sample + 1, first_ + count_, elapsed, left);
  } else {
    const auto per_line = static_cast<std::size_t>(std::max(1.0, std::round(1.0 / period_s_)));
    if (done % per_line != 0 && done != count_) return;
    std::fprintf(out_, "sample %zu/%zu  %.1f s elapsed, %.1f s left\n", r.sample + 1, first_ + count_, elapsed, left);
  }
  // A reader gone (EPIPE) or a full disk: progress is not worth a failing write per cycle.
  if (std::fflush(out_) != 0 || std::ferror(out_)) failed_ = true;
}

void ProgressDisplay::finish() {
  if (failed_) return;
  if (terminal_) std::fputs("\n", out_);
  std::fflush(out_);
}

}  // namespace scara::executor
