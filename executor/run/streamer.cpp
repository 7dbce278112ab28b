#include "executor/run/streamer.hpp"

#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cmath>

#include "executor/dynamixel/control_table.hpp"
#include "executor/dynamixel/protocol2.hpp"
#include "executor/run/catch_up.hpp"
#include "executor/run/preflight.hpp"
#include "executor/run/realtime.hpp"
#include "base/number_text.hpp"
#include "robot/servo_conversion.hpp"
#include "robot/units.hpp"

namespace scara::executor {
namespace {

// Tries to read why a Protocol 2.0 servo raised its Alert, before the stop.
constexpr int kHardwareStatusAttempts = 3;
// Sample 0's deadline this long after the stream starts, so that it is not late by the setup.
constexpr std::int64_t kStartLeadNs = 1'000'000;
constexpr double kSPerNs = 1e-9;
constexpr double kUsPerNs = 1e-3;
constexpr double kNsPerS = 1e9;
constexpr double kMsPerS = 1e3;
// A following error shown in mm to the µm, in deg to the hundredth.
constexpr int kMmDecimals = 3;
constexpr int kDegDecimals = 2;
// A following error this soon after a bus silence names the silence.
constexpr std::int64_t kSilenceBlameNs = 1'000'000'000;

// A following error in its display unit.
std::string display_value(std::size_t joint, double value) {
  const int decimals = joint == 0 ? kMmDecimals : kDegDecimals;
  return scara::concat(scara::format_fixed(robot::joint_display_value(joint, value), decimals), " ",
                         robot::joint_display_unit(joint));
}

}  // namespace

void StallStats::add(const StallStats& other) {
  host_stalls += other.host_stalls;
  longest_host_stall_s = std::max(longest_host_stall_s, other.longest_host_stall_s);
  timeline_shift_s += other.timeline_shift_s;
  catch_up_holds += other.catch_up_holds;
  longest_catch_up_s = std::max(longest_catch_up_s, other.longest_catch_up_s);
  resume_ramps += other.resume_ramps;
  longest_resume_ramp_s = std::max(longest_resume_ramp_s, other.longest_resume_ramp_s);
  resume_delay_s += other.resume_delay_s;
  bus_silences += other.bus_silences;
  longest_bus_silence_s = std::max(longest_bus_silence_s, other.longest_bus_silence_s);
}

void goal_entries(const robot::RobotDescription& robot, const std::array<std::int32_t, robot::kJointCount>& goal_tick,
                  const std::array<std::uint16_t, robot::kJointCount>& moving_speed, const std::array<bool, robot::kJointCount>& active,
                  std::vector<SyncWriteEntry>& entries) {
  const bool v2 = robot.bus.protocol == robot::Protocol::v2;
  entries.resize(static_cast<std::size_t>(std::count(active.begin(), active.end(), true)));
  auto entry = entries.begin();
  for (std::size_t k = 0; k < robot::kJointCount; ++k) {
    if (!active[k]) continue;
    entry->id = static_cast<std::uint8_t>(robot.joints[k].servo.id);
    const auto speed = moving_speed[k];
    if (v2) {
      const auto goal = static_cast<std::uint32_t>(goal_tick[k]);
      entry->data.assign({low_byte(speed), high_byte(speed), 0, 0});
      append_le(entry->data, goal, 4);
    } else {
      const auto goal = static_cast<std::uint16_t>(static_cast<std::int16_t>(goal_tick[k]));
      entry->data.assign({low_byte(goal), high_byte(goal), low_byte(speed), high_byte(speed)});
    }
    ++entry;
  }
}

bool send_goals(Bus& bus, const robot::RobotDescription& robot, const std::array<std::int32_t, robot::kJointCount>& goal_tick,
                const std::array<std::uint16_t, robot::kJointCount>& moving_speed, const std::array<bool, robot::kJointCount>& active,
                std::vector<SyncWriteEntry>& entries) {
  const MotionRegisters& regs = motion_registers(robot.bus.protocol);
  goal_entries(robot, goal_tick, moving_speed, active, entries);
  return bus.sync_write(regs.goal_write, regs.goal_write_bytes, entries);
}

bool send_goals(Bus& bus, const robot::RobotDescription& robot, const std::array<std::int32_t, robot::kJointCount>& goal_tick,
                const std::array<std::uint16_t, robot::kJointCount>& moving_speed, const std::array<bool, robot::kJointCount>& active) {
  std::vector<SyncWriteEntry> entries;
  return send_goals(bus, robot, goal_tick, moving_speed, active, entries);
}

namespace {

std::string milliseconds_text(double s) { return scara::concat(scara::format_fixed(s * kMsPerS, 1), " ms"); }

// One stream: the timeline, the read rotation, the per-servo failure counts and the stop.
class StreamRun {
 public:
  StreamRun(Bus& bus, const robot::RobotDescription& robot, std::span<const robot::ProgramSample> samples,
            const StreamOptions& options)
      : bus_(bus), robot_(robot), samples_(samples), options_(options),
        period_ns_(static_cast<std::int64_t>(std::llround(options.period_s * kNsPerS))),
        max_stall_ns_(static_cast<std::int64_t>(std::llround(options.max_stall_s * kNsPerS))) {
    if (!options_.active[next_read_]) advance_read();
  }

  StreamResult run(CycleObserver* observer) {
    t0_ns_ = monotonic_ns() + kStartLeadNs;
    last_reply_ns_ = t0_ns_;
    for (std::size_t i = 0; i < samples_.size() && !result_.stop;) {
      const std::size_t cycles_before = cycles_sent_;
      CycleRecord record = cycle(i);
      // A cycle stopped before its goals went out (a signal, a stall, a failed write) is no row.
      if (observer && cycles_sent_ > cycles_before) observer->on_cycle(record);
      if (result_.stop) break;
      if (catch_up_.holding()) hold(i);
      else if (unanswered_) {  // no servo answered: the same goals again
        shift_ns_ += period_ns_;
        waited_ = true;
      } else {
        end_hold();
        if (resume()) ++i;
      }
    }
    end_hold();
    result_.stalls.timeline_shift_s = static_cast<double>(shift_ns_) * kSPerNs;
    return std::move(result_);
  }

 private:
  void advance_read() {
    for (std::size_t n = 0; n < robot::kJointCount; ++n) {
      next_read_ = (next_read_ + 1) % robot::kJointCount;
      if (options_.active[next_read_]) return;
    }
  }

  std::optional<std::size_t> witness_for(std::size_t k) const {
    for (std::size_t n = 1; n < robot::kJointCount; ++n) {
      const std::size_t j = (k + n) % robot::kJointCount;
      if (options_.active[j]) return j;
    }
    return std::nullopt;
  }

  void stop(std::size_t i, StopReason::Kind kind, std::optional<std::size_t> joint, std::string message) {
    const std::size_t index = options_.first_sample_index + i;
    result_.stop = StopReason{kind, joint, index, std::move(message) + " at " + options_.sample_label + " " + std::to_string(index)};
  }

  // Waits for sample i's deadline; a wake-up more than a period late is a host stall, and the
  // rest of the timeline moves by it. False when the stall is past the limit (stopped).
  bool wait_for_deadline(std::size_t i, CycleRecord& record) {
    const std::int64_t deadline_ns = t0_ns_ + shift_ns_ + static_cast<std::int64_t>(i) * period_ns_;
    sleep_until_ns(deadline_ns);
    const std::int64_t late_ns = monotonic_ns() - deadline_ns;
    record.lateness_us = static_cast<double>(late_ns) * kUsPerNs;
    if (late_ns <= period_ns_) return true;
    const double late_s = static_cast<double>(late_ns) * kSPerNs;
    StallStats& stalls = result_.stalls;
    ++stalls.host_stalls;
    stalls.longest_host_stall_s = std::max(stalls.longest_host_stall_s, late_s);
    if (late_ns > max_stall_ns_) {
      stop(i, StopReason::Kind::stalled, std::nullopt,
           "the host stalled for " + milliseconds_text(late_s) + " (this thread did not run; ridden through up to " +
               milliseconds_text(options_.max_stall_s) + ")");
      return false;
    }
    shift_ns_ += late_ns;
    waited_ = true;
    return true;
  }

  // Following error of a present position against the goal the servo was following: the one
  // sent in the cycle before (the bus matches each reply to its own READ, so the position is fresh).
  double following_error(std::size_t k, std::int32_t present_tick) const {
    const robot::JointDescription& joint = robot_.joints[k];
    return std::abs(robot::tick_to_joint(joint, present_tick) - robot::tick_to_joint(joint, samples_[followed_sample_].goal_tick[k]));
  }

  // Cycle i found a servo behind: the next cycle sends sample i again, one period later (so
  // does a cycle no servo answered in time: the link may be holding the goals back, and goals
  // that arrive late at once must not leave the servos behind; the stall limits bound the wait).
  // A hold longer than the stall limit stops: the servo does not close the gap.
  void hold(std::size_t i) {
    if (hold_cycles_++ == 0) ++result_.stalls.catch_up_holds;
    shift_ns_ += period_ns_;
    waited_ = true;
    const double held_s = static_cast<double>(hold_cycles_) * options_.period_s;
    result_.stalls.longest_catch_up_s = std::max(result_.stalls.longest_catch_up_s, held_s);
    if (held_s <= options_.max_stall_s) return;
    for (std::size_t k = 0; k < robot::kJointCount; ++k) {
      if (!catch_up_.behind(k)) continue;
      const robot::JointDescription& joint = robot_.joints[k];
      return stop(i, StopReason::Kind::following_error, k,
                  servo_name(robot_, k) + " stayed behind its goal (following error " + display_value(k, last_error_[k]) +
                      ", its limit " + display_value(k, joint.limits.following_error) + ") while the timeline waited " +
                      milliseconds_text(held_s) + " for it");
    }
  }

  void end_hold() { hold_cycles_ = 0; }

  // After the timeline waited, the resume ramp (catch_up.hpp): whether the next cycle sends the
  // next sample; if not, this one again a period later.
  bool resume() {
    StallStats& stalls = result_.stalls;
    if (waited_) {
      waited_ = false;
      ramp_.start();
      ++stalls.resume_ramps;
    }
    if (!ramp_.active()) return true;
    const bool next = ramp_.advance();
    stalls.longest_resume_ramp_s = std::max(stalls.longest_resume_ramp_s, ramp_.cycles() * options_.period_s);
    if (next) return true;
    shift_ns_ += period_ns_;
    stalls.resume_delay_s += options_.period_s;
    return false;
  }

  // The answered read of servo k in cycle i: error bit, following error.
  void on_reply(std::size_t i, std::size_t k, const StatusReply& reply, CycleRecord& record) {
    const robot::JointDescription& joint = robot_.joints[k];
    note_on_time_reply();
    if (reply.error != 0) {
      stop(i, StopReason::Kind::servo_error, k, servo_name(robot_, k) + " reports " + error_text(k, reply.error));
      return;
    }
    const std::int32_t present = decode_position(joint.servo, reply.data);
    const double error = following_error(k, present);
    last_error_[k] = error;
    if (options_.check_following_error) catch_up_.on_error(k, error);
    record.present[k] = present;
    record.joint_following_error[k] = error;
    if (!record.read_joint) {
      record.read_joint = k;
      record.present_tick = present;
      record.following_error = error;
    }
    silent_[k] = corrupt_[k] = 0;
    if (options_.check_following_error && error > joint.limits.following_error)
      stop(i, StopReason::Kind::following_error, k,
           servo_name(robot_, k) + " following error " + display_value(k, error) + " is over its limit " +
               display_value(k, joint.limits.following_error) + after_silence_text());
  }

  // A status error as text; a Protocol 2.0 Alert is explained by the servo's Hardware Error Status.
  std::string error_text(std::size_t k, std::uint8_t error) {
    std::string text = describe_status_error(bus_.protocol(), error);
    if (bus_.protocol() != robot::Protocol::v2 || !(error & protocol2::kAlertBit)) return text;
    for (int attempt = 0; attempt < kHardwareStatusAttempts; ++attempt)  // the stop waits for it: no cycle is due
      if (auto hw = bus_.read(servo_id(k), reg2::kHardwareErrorStatus, 1); hw && hw->data.size() == 1)
        return text + ": " + describe_hardware_error(hw->data[0]);
    return scara::concat(text, " (Hardware Error Status (address ", std::to_string(reg2::kHardwareErrorStatus), ") unread)");
  }

  void note_on_time_reply() {
    const std::int64_t now_ns = monotonic_ns();
    unanswered_ = false;
    if (bus_silent_) {
      bus_silent_ = false;
      result_.stalls.longest_bus_silence_s =
          std::max(result_.stalls.longest_bus_silence_s, static_cast<double>(now_ns - last_reply_ns_) * kSPerNs);
      last_silence_ = {now_ns, now_ns - last_reply_ns_};
    }
    last_reply_ns_ = now_ns;
  }

  // "; 40.0 ms after the bus was silent for 90.0 ms ...": a following error right after a silence
  // is the link's doing (goals held back, then delivered at once), not the servo's.
  std::string after_silence_text() const {
    const std::int64_t since_ns = monotonic_ns() - last_silence_.end_ns;
    if (last_silence_.length_ns == 0 || since_ns > kSilenceBlameNs) return "";
    return "; " + milliseconds_text(static_cast<double>(since_ns) * kSPerNs) + " after the bus was silent for " +
           milliseconds_text(static_cast<double>(last_silence_.length_ns) * kSPerNs) +
           " (the link or the host held the goals back, then delivered them at once)";
  }

  std::uint8_t servo_id(std::size_t k) const { return static_cast<std::uint8_t>(robot_.joints[k].servo.id); }

  // Servo k has not answered silent_reads_limit reads in a row. The bus delivers in order: if k's
  // late replies came, or another servo does not answer either, the link or the host is slow
  // (ridden through up to max_stall_s without an on-time reply); if another servo answers its
  // READ, sent after k's, with none of k's replies before it, k is silent.
  void on_read_limit(std::size_t i, std::size_t k) {
    const std::string name = servo_name(robot_, k);
    const std::string silent_text = name + " stopped answering (" + std::to_string(silent_[k]) + " reads unanswered)";
    const std::optional<std::size_t> j = witness_for(k);
    std::optional<Expected<StatusReply, BusFailure>> witness;
    if (j) witness = bus_.read(servo_id(*j), regs_.present_position, regs_.position_bytes);
    if (witness && !*witness && witness->error().kind == BusFailure::Kind::io)
      return stop(i, StopReason::Kind::io, std::nullopt, "serial port I/O error (" + witness->error().port_error + ")");
    const bool answered_late = bus_.late_replies(servo_id(k)) > late_replies_before_[k];
    if (witness && *witness) note_on_time_reply();
    if (answered_late) {
      silent_[k] = 0;  // alive, only slow: counted afresh
      return;
    }
    if (!j || (witness && *witness)) {
      stop(i, StopReason::Kind::servo_silent, k, silent_text + (j ? "; " + servo_name(robot_, *j) + " answers" : ""));
      return;
    }
    if (!bus_silent_) {
      bus_silent_ = true;
      ++result_.stalls.bus_silences;
    }
  }

  // No on-time reply from any servo for longer than the stall limit: the stream is blind.
  void check_feedback_age(std::size_t i) {
    const double age_s = static_cast<double>(monotonic_ns() - last_reply_ns_) * kSPerNs;
    if (bus_silent_) result_.stalls.longest_bus_silence_s = std::max(result_.stalls.longest_bus_silence_s, age_s);
    if (age_s > options_.max_stall_s) {
      result_.stalls.longest_bus_silence_s = std::max(result_.stalls.longest_bus_silence_s, age_s);
      stop(i, StopReason::Kind::stalled, std::nullopt,
           "no servo answered in time for " + milliseconds_text(age_s) +
               ": the serial link or the host stalled, or the bus lost power; ridden through up to " +
               milliseconds_text(options_.max_stall_s));
    }
  }

  CycleRecord cycle(std::size_t i) {
    CycleRecord record;
    record.sample = options_.first_sample_index + i;
    record.t_s = static_cast<double>(i) * options_.period_s;
    if (!wait_for_deadline(i, record)) return record;
    if (options_.stop_requested && options_.stop_requested->load()) {
      stop(i, StopReason::Kind::interrupted, std::nullopt, "stopped by signal");
      return record;
    }
    const std::size_t bytes_before = bus_.traffic().bytes_out + bus_.traffic().bytes_in;
    const robot::ProgramSample& sample = samples_[i];
    record.goal_tick = sample.goal_tick;
    record.pen_down = sample.pen_down;
    followed_sample_ = last_sent_sample_;
    const auto speeds = catch_up_.holding() ? catch_up_.speeds(sample.moving_speed) : sample.moving_speed;
    if (!send_goals(bus_, robot_, sample.goal_tick, speeds, options_.active, entries_)) {
      stop(i, StopReason::Kind::io, std::nullopt, "serial port I/O error (" + bus_.port_error() + ") sending the goals");
      return record;
    }
    ++cycles_sent_;
    if (i == result_.samples_sent) ++result_.samples_sent;  // a held sample is sent again, counted once
    last_sent_sample_ = i;
    result_.last_goal_tick = sample.goal_tick;

    unanswered_ = true;
    if (bus_.protocol() == robot::Protocol::v2) read_all(i, record);
    else read_one(i, record);
    record.bus_bytes = bus_.traffic().bytes_out + bus_.traffic().bytes_in - bytes_before;
    return record;
  }

  // Protocol 1.0: one READ of the next servo in turn.
  void read_one(std::size_t i, CycleRecord& record) {
    const std::size_t k = next_read_;
    auto reply = bus_.read(servo_id(k), regs_.present_position, regs_.position_bytes);
    if (reply) {
      on_reply(i, k, *reply, record);
      advance_read();
    } else {
      on_failed_read(i, k, reply.error(), false);
    }
  }

  // Protocol 2.0: one SYNC_READ of every active servo, starting with the next in turn (so a
  // silent servo, which holds back those listed after it, does not always hide the same ones).
  void read_all(std::size_t i, CycleRecord& record) {
    std::array<std::uint8_t, robot::kJointCount> ids{};
    std::array<std::size_t, robot::kJointCount> joints{};
    std::size_t n = 0;
    for (std::size_t step = 0; step < robot::kJointCount; ++step) {
      const std::size_t k = (next_read_ + step) % robot::kJointCount;
      if (!options_.active[k]) continue;
      ids[n] = servo_id(k);
      joints[n++] = k;
    }
    advance_read();
    if (n == 0) return;
    // Moved out of the bus: a witness or Hardware Error Status read below is a new transaction.
    replies_.clear();
    for (auto& r : bus_.sync_read(regs_.present_position, regs_.position_bytes, std::span(ids.data(), n)))
      replies_.push_back(std::move(r));
    const auto& results = replies_;
    const bool any_answered = std::any_of(results.begin(), results.end(), [](const auto& r) { return r.has_value(); });
    // No servo answered: the bus is silent in this cycle (or its first servo is, holding back the rest).
    if (!any_answered && !bus_silent_) {
      bus_silent_ = true;
      ++result_.stalls.bus_silences;
    }
    bool failure_seen = false;
    for (std::size_t idx = 0; idx < n && !result_.stop; ++idx) {
      const std::size_t k = joints[idx];
      if (results[idx]) on_reply(i, k, *results[idx], record);
      else if (!failure_seen) {
        // Only the first servo without an answer is counted: the ones after it may only be held back.
        failure_seen = true;
        on_failed_read(i, k, results[idx].error(), any_answered);
      }
    }
  }

  // A read of servo k that got no valid status. witnessed: another servo answered in this cycle.
  void on_failed_read(std::size_t i, std::size_t k, const BusFailure& failure, bool witnessed) {
    if (failure.kind == BusFailure::Kind::io) {
      stop(i, StopReason::Kind::io, std::nullopt, "serial port I/O error (" + failure.port_error + ") reading " + servo_name(robot_, k));
    } else if (failure.kind == BusFailure::Kind::timeout) {
      if (silent_[k]++ == 0) late_replies_before_[k] = bus_.late_replies(servo_id(k));
      if (silent_[k] >= options_.silent_reads_limit) {
        if (witnessed && bus_.late_replies(servo_id(k)) == late_replies_before_[k])
          stop(i, StopReason::Kind::servo_silent, k,
               servo_name(robot_, k) + " stopped answering (" + std::to_string(silent_[k]) + " reads unanswered); the other servos answer");
        else if (witnessed)
          silent_[k] = 0;  // its late replies came: alive, only slow
        else
          on_read_limit(i, k);
      }
      if (!result_.stop) check_feedback_age(i);
    } else if (++corrupt_[k] >= options_.corrupt_reads_limit) {
      stop(i, StopReason::Kind::corrupt_replies, k, servo_name(robot_, k) + " sent " + std::to_string(corrupt_[k]) + " corrupt replies in a row");
    }
  }

  Bus& bus_;
  const robot::RobotDescription& robot_;
  const MotionRegisters& regs_ = motion_registers(robot_.bus.protocol);
  std::span<const robot::ProgramSample> samples_;
  const StreamOptions& options_;
  const std::int64_t period_ns_;
  const std::int64_t max_stall_ns_;
  StreamResult result_;
  std::int64_t t0_ns_ = 0;
  std::int64_t shift_ns_ = 0;          // the timeline's delay after host stalls, silences, holds and resume ramps
  CatchUp catch_up_{robot_};
  ResumeRamp ramp_;
  bool waited_ = false;                // the timeline waited since the last sample moved on: a ramp follows
  std::size_t cycles_sent_ = 0;        // cycles whose goals went out, held ones included
  int hold_cycles_ = 0;                // cycles the present hold has sent the same sample
  std::size_t last_sent_sample_ = 0;   // the sample of the last SYNC_WRITE (a held one repeats)
  std::size_t followed_sample_ = 0;    // ... before this cycle's: the goal the servos were following
  std::array<double, robot::kJointCount> last_error_{};            // each joint's last following error
  std::int64_t last_reply_ns_ = 0;     // when any servo last answered
  bool unanswered_ = false;            // no servo answered this cycle's read in time
  struct Silence {
    std::int64_t end_ns = 0, length_ns = 0;
  } last_silence_;                     // the last bus silence that ended
  bool bus_silent_ = false;            // a witness read failed too, and no servo has answered since
  std::array<int, robot::kJointCount> silent_{};        // consecutive unanswered reads per servo
  std::array<std::size_t, robot::kJointCount> late_replies_before_{};  // the bus's late-reply count of the servo then
  std::array<int, robot::kJointCount> corrupt_{};
  std::size_t next_read_ = 0;
  // Reused every cycle: the SYNC_WRITE's entries, the SYNC_READ's results.
  std::vector<SyncWriteEntry> entries_;
  std::vector<Expected<StatusReply, BusFailure>> replies_;
};

}  // namespace

StreamResult stream_samples(Bus& bus, const robot::RobotDescription& robot,
                            std::span<const robot::ProgramSample> samples, const StreamOptions& options,
                            CycleObserver* observer) {
  return StreamRun(bus, robot, samples, options).run(observer);
}

}  // namespace scara::executor
