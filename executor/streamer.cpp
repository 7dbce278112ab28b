#include "executor/streamer.hpp"

#include <time.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "executor/control_table.hpp"
#include "executor/preflight.hpp"
#include "executor/realtime.hpp"
#include "robot/exit_codes.hpp"
#include "robot/servo_conversion.hpp"

namespace scara::executor {
namespace {

std::string display_value(const robot::JointDescription& joint, double value) {
  char text[48];
  if (joint.type == robot::JointType::prismatic) std::snprintf(text, sizeof text, "%.3f mm", value);
  else std::snprintf(text, sizeof text, "%.2f deg", value * 180.0 / std::numbers::pi);
  return text;
}

}  // namespace

int StopReason::exit_code() const {
  switch (kind) {
    case Kind::interrupted: return kExitInterrupted;
    case Kind::servo_silent: return kExitServoSilent;
    case Kind::corrupt_replies: return kExitCorruptReplies;
    case Kind::servo_error: return kExitServoError;
    case Kind::following_error: return kExitFollowingError;
    case Kind::io: return kExitServoSilent;
  }
  return kExitInternal;
}

std::vector<SyncWriteEntry> goal_entries(const robot::RobotDescription& robot, const std::array<std::int32_t, 4>& goal_tick,
                                         const std::array<std::uint16_t, 4>& moving_speed, const std::array<bool, 4>& active) {
  std::vector<SyncWriteEntry> entries;
  for (std::size_t k = 0; k < robot::kJointCount; ++k) {
    if (!active[k]) continue;
    const auto goal = static_cast<std::uint16_t>(static_cast<std::int16_t>(goal_tick[k]));
    entries.push_back({static_cast<std::uint8_t>(robot.joints[k].servo.id),
                       {low_byte(goal), high_byte(goal), low_byte(moving_speed[k]), high_byte(moving_speed[k])}});
  }
  return entries;
}

StreamResult stream_samples(Bus& bus, const robot::RobotDescription& robot,
                            std::span<const robot::ProgramSample> samples, const StreamOptions& options,
                            CycleObserver* observer) {
  StreamResult result;
  const auto period_ns = static_cast<std::int64_t>(std::llround(options.period_s * 1e9));
  const std::int64_t t0_ns = monotonic_ns() + 1000000;  // 1 ms lead so sample 0 is not late by setup
  std::array<int, 4> silent{};
  std::array<int, 4> corrupt{};
  std::size_t next_read = 0;
  auto advance_read = [&] {
    for (std::size_t n = 0; n < robot::kJointCount; ++n) {
      next_read = (next_read + 1) % robot::kJointCount;
      if (options.active[next_read]) return;
    }
  };
  if (!options.active[next_read]) advance_read();

  for (std::size_t i = 0; i < samples.size(); ++i) {
    const std::size_t index = options.first_sample_index + i;
    const std::int64_t deadline_ns = t0_ns + static_cast<std::int64_t>(i) * period_ns;
    sleep_until_ns(deadline_ns);
    CycleRecord record;
    record.sample = index;
    record.t_s = static_cast<double>(i) * options.period_s;
    record.lateness_us = static_cast<double>(monotonic_ns() - deadline_ns) * 1e-3;
    auto stop = [&](StopReason::Kind kind, std::optional<std::size_t> joint, std::string message) {
      result.stop = StopReason{kind, joint, index, std::move(message) + " at " + options.sample_label + " " + std::to_string(index)};
    };
    if (options.stop_requested && options.stop_requested->load()) {
      stop(StopReason::Kind::interrupted, std::nullopt, "stopped by signal");
      break;
    }
    const std::size_t bytes_before = bus.traffic().bytes_out + bus.traffic().bytes_in;
    const robot::ProgramSample& sample = samples[i];
    record.goal_tick = sample.goal_tick;
    if (!bus.sync_write(reg::kGoalPosition, 4, goal_entries(robot, sample.goal_tick, sample.moving_speed, options.active))) {
      stop(StopReason::Kind::io, std::nullopt, "serial port write failed");
      break;
    }
    ++result.samples_sent;
    result.last_goal_tick = sample.goal_tick;

    const std::size_t k = next_read;
    const robot::JointDescription& joint = robot.joints[k];
    const std::string name = servo_name(robot, k);
    auto reply = bus.read(static_cast<std::uint8_t>(joint.servo.id), reg::kPresentPosition, 2);
    if (reply) {
      silent[k] = corrupt[k] = 0;
      if (reply->error != 0) {
        stop(StopReason::Kind::servo_error, k, name + " reports " + describe_status_error(reply->error));
      } else {
        record.read_joint = k;
        record.present_tick = decode_position(joint.servo, make_word(reply->data[0], reply->data[1]));
        const robot::ProgramSample& previous = samples[i > 0 ? i - 1 : 0];
        record.following_error = std::abs(robot::tick_to_joint(joint, record.present_tick) -
                                          robot::tick_to_joint(joint, previous.goal_tick[k]));
        if (options.check_following_error && record.following_error > joint.limits.following_error)
          stop(StopReason::Kind::following_error, k,
               name + " following error " + display_value(joint, record.following_error) + " is over its limit " +
                   display_value(joint, joint.limits.following_error));
        advance_read();
      }
    } else if (reply.error().kind == BusFailure::Kind::io) {
      stop(StopReason::Kind::io, std::nullopt, "serial port I/O error reading " + name);  // the port, not the servo
    } else if (reply.error().kind == BusFailure::Kind::timeout) {
      if (++silent[k] >= options.silent_reads_limit)
        stop(StopReason::Kind::servo_silent, k, name + " stopped answering (" + std::to_string(silent[k]) + " reads unanswered)");
    } else if (++corrupt[k] >= options.corrupt_reads_limit) {
      stop(StopReason::Kind::corrupt_replies, k, name + " sent " + std::to_string(corrupt[k]) + " corrupt replies in a row");
    }
    record.bus_bytes = bus.traffic().bytes_out + bus.traffic().bytes_in - bytes_before;
    if (observer) observer->on_cycle(record);
    if (result.stop) break;
  }
  return result;
}

}  // namespace scara::executor
