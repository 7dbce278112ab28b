#include "executor/run/run_log.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>

#include "base/number_text.hpp"
#include "robot/kinematics.hpp"
#include "robot/servo_conversion.hpp"
#include "robot/units.hpp"

namespace scara::executor {
namespace {

using scara::concat;
using scara::format_fixed;
using scara::left_aligned;

constexpr double kMsPerS = 1e3;
constexpr std::size_t kJointNameWidth = 6;  // "theta2": the summary's values in one column
// The bar on a terminal: its width in characters, redrawn every so many cycles.
constexpr std::size_t kBarWidth = 30;
constexpr std::size_t kTerminalEveryCycles = 10;

}  // namespace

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

std::string format_summary(const RunSummary& summary) {
  std::string out = concat("lateness over ", std::to_string(summary.cycles), " cycles: p50 ", format_fixed(summary.lateness.p50_us, 0),
                           " us, p99 ", format_fixed(summary.lateness.p99_us, 0), " us, max ",
                           format_fixed(summary.lateness.max_us, 0), " us; ", std::to_string(summary.late_cycles),
                           " cycles over one period late\n");
  for (std::size_t k = 0; k < robot::kJointCount; ++k)
    out += concat("max following error ", left_aligned(robot::kJointNames[k], kJointNameWidth), " ",
                  format_fixed(robot::joint_display_value(k, summary.max_following_error[k]), 3), " ",
                  robot::joint_display_unit(k), " (", format_fixed(summary.max_following_error_tool_mm[k], 3),
                  " mm at the tool)",
                  summary.max_following_error[k] > 0.5 * summary.following_error_limit[k]
                      ? concat(": OVER HALF its limit ",
                               format_fixed(robot::joint_display_value(k, summary.following_error_limit[k]), 3), " ",
                               robot::joint_display_unit(k), ", at sample ",
                               std::to_string(summary.max_following_error_sample[k]), " with the pen ",
                               summary.max_following_error_pen_down[k] ? "down" : "up")
                      : std::string(),
                  "\n");
  out += concat("bus bytes per cycle: mean ", format_fixed(summary.mean_bus_bytes, 1), ", max ",
                std::to_string(summary.max_bus_bytes), "\n");
  return out;
}

std::string format_stalls(const StallStats& stalls) {
  std::string text = stalls.host_stalls == 0 && stalls.bus_silences == 0
                         ? std::string("stalls: none\n")
                         : concat("stalls ridden through: host ", std::to_string(stalls.host_stalls), " (longest ",
                                  format_fixed(stalls.longest_host_stall_s * kMsPerS, 1), " ms, the run ended ",
                                  format_fixed(stalls.timeline_shift_s * kMsPerS, 1), " ms later than planned), bus silent ",
                                  std::to_string(stalls.bus_silences), " (longest ",
                                  format_fixed(stalls.longest_bus_silence_s * kMsPerS, 1), " ms)\n");
  if (stalls.catch_up_holds > 0)
    text += concat("caught up: the timeline waited ", std::to_string(stalls.catch_up_holds),
                   " times for a servo behind its goal (longest ", format_fixed(stalls.longest_catch_up_s * kMsPerS, 1),
                   " ms)\n");
  if (stalls.resume_ramps > 0)
    text += concat("resumed slower: ", std::to_string(stalls.resume_ramps),
                   " times after the timeline waited, from half the planned rate up to it (longest ramp ",
                   format_fixed(stalls.longest_resume_ramp_s * kMsPerS, 1), " ms, adding ",
                   format_fixed(stalls.resume_delay_s * kMsPerS, 1), " ms to the run)\n");
  return text;
}

RunLogFile::~RunLogFile() {
  if (file_) std::fclose(file_);
  if (created_ && !started_) ::unlink(path_.c_str());
}

std::optional<std::string> RunLogFile::open(const std::string& path) {
  path_ = path;
  int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOCTTY | O_CLOEXEC, 0666);
  created_ = fd >= 0;
  if (fd < 0 && errno == EEXIST) fd = ::open(path.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC);
  if (fd < 0) return concat("cannot write ", path, ": ", std::strerror(errno));
  struct stat st{};
  if (::fstat(fd, &st) != 0 || !(S_ISREG(st.st_mode) || S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode))) {
    ::close(fd);
    return concat("cannot write ", path, ": not a regular file, a character device or a FIFO");
  }
  file_ = ::fdopen(fd, "w");
  if (!file_) {
    ::close(fd);
    return concat("cannot write ", path, ": ", std::strerror(errno));
  }
  return std::nullopt;
}

std::optional<std::string> RunLogFile::start() {
  started_ = true;
  struct stat st{};
  if (::fstat(::fileno(file_), &st) == 0 && S_ISREG(st.st_mode) && ::ftruncate(::fileno(file_), 0) != 0)
    return concat("cannot empty ", path_, ": ", std::strerror(errno));
  return std::nullopt;
}

RunLog::RunLog(const robot::RobotDescription& robot, std::FILE* csv, double period_s)
    : robot_(robot), csv_(csv), period_s_(period_s) {
  for (std::size_t k = 0; k < robot::kJointCount; ++k) summary_.following_error_limit[k] = robot.joints[k].limits.following_error;
  if (csv_) {
    std::fputs("phase,sample,t_s,lateness_us,goal_d1,goal_theta2,goal_theta3,goal_theta4,"
               "present_d1,present_theta2,present_theta3,present_theta4,following_error,bus_bytes\n",
               csv_);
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
    row_.clear();  // keeps its capacity: no allocation per row
    const auto field = [this](std::string_view text) { row_.append(",").append(text); };
    row_.append(phase_);
    field(std::to_string(r.sample));
    field(format_fixed(r.t_s, 3));
    field(format_fixed(r.lateness_us, 1));
    for (std::int32_t goal : r.goal_tick) field(std::to_string(goal));
    for (const std::optional<std::int32_t>& present : r.present) field(present ? std::to_string(*present) : std::string());
    field(r.read_joint ? format_fixed(robot::joint_display_value(*r.read_joint, r.following_error), 4) : std::string());
    field(std::to_string(r.bus_bytes));
    row_.append("\n");
    std::fwrite(row_.data(), 1, row_.size(), csv_);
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
    if (error > summary_.max_following_error[k]) {
      summary_.max_following_error[k] = error;
      summary_.max_following_error_sample[k] = r.sample;
      summary_.max_following_error_pen_down[k] = r.pen_down;
    }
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
                                 double period_s, std::string label)
    : out_(out), terminal_(terminal), first_(first_sample), count_(sample_count), period_s_(period_s), label_(std::move(label)) {}

void ProgressDisplay::on_cycle(const CycleRecord& r) {
  if (failed_) return;
  ++cycles_;
  const std::size_t done = r.sample + 1 - first_;
  const double elapsed = static_cast<double>(done) * period_s_;
  const double left = static_cast<double>(count_ - std::min(done, count_)) * period_s_;
  const auto per_line = static_cast<std::size_t>(std::max(1.0, std::round(1.0 / period_s_)));
  if (done != count_ && (terminal_ ? cycles_ % kTerminalEveryCycles != 0 : done % per_line != 0)) return;
  const std::string counts = concat(std::to_string(r.sample + 1), "/", std::to_string(first_ + count_), "  ", format_fixed(elapsed, 1),
                                    " s elapsed, ", format_fixed(left, 1), " s left");
  if (terminal_) {
    const std::size_t filled =
        std::min(kBarWidth, static_cast<std::size_t>(static_cast<double>(kBarWidth * done) / static_cast<double>(count_)));
    std::fputs(concat("\r", label_ == "sample" ? "" : label_ + " ", "[", std::string(filled, '#'), std::string(kBarWidth - filled, ' '),
                      "] ", counts, " ").c_str(), out_);
  } else {
    std::fputs(concat(label_, " ", counts, "\n").c_str(), out_);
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
