#include "executor/executor.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <memory>

#include "executor/bus.hpp"
#include "executor/control_table.hpp"
#include "executor/joint_move.hpp"
#include "executor/preflight.hpp"
#include "executor/realtime.hpp"
#include "executor/run_log.hpp"
#include "executor/streamer.hpp"
#include "robot/exit_codes.hpp"
#include "robot/program_check.hpp"
#include "robot/servo_conversion.hpp"

namespace scara::executor {
namespace {

using robot::kJointCount;

// Torque Enable: tries and reply allowance, pre-flight's (executor/preflight.cpp).
constexpr int kTorqueAttempts = 3;
constexpr int kTorqueTurnaroundUs = 20000;

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

// What hold_present did: the held ticks (nothing if unread) and whether the hold was sent.
struct HoldResult {
  std::array<std::optional<std::int32_t>, kJointCount> held{};
  bool sent = false;   //!< a SYNC_WRITE went out to at least one servo
  std::string reason;  //!< why not, when !sent
};

// Tells every active servo to hold where it is now.
HoldResult hold_present(Bus& bus, const robot::RobotDescription& robot, std::array<bool, kJointCount>& active) {
  HoldResult result;
  std::array<std::int32_t, kJointCount> goal{};
  std::array<std::uint16_t, kJointCount> speed{};
  for (std::size_t k = 0; k < kJointCount; ++k) {
    if (!active[k]) continue;
    const robot::JointDescription& joint = robot.joints[k];
    const MotionRegisters& regs = motion_registers(robot.bus.protocol);
    auto r = bus.read(static_cast<std::uint8_t>(joint.servo.id), regs.present_position, regs.position_bytes);
    if (!r) {
      active[k] = false;
      continue;
    }
    goal[k] = decode_position(joint.servo, r->data);
    result.held[k] = goal[k];
    speed[k] = static_cast<std::uint16_t>(std::max(1.0, std::ceil(robot::joint_speed_to_moving_speed(joint, 0.1 * joint.limits.velocity))));
  }
  if (std::none_of(active.begin(), active.end(), [](bool a) { return a; })) {
    result.reason = "no servo answered a read of its present position";
  } else if (!send_goals(bus, robot, goal, speed, active)) {
    result.reason = "serial port write failed";
  } else {
    result.sent = true;
  }
  return result;
}

// "; arm held" or why the hold was not sent.
std::string hold_text(const HoldResult& hold) {
  return hold.sent ? "; arm held" : "; hold NOT sent (" + hold.reason + ")";
}

}  // namespace

ExecuteOutcome execute_program(SerialPort& port, const robot::RobotDescription& robot, const formats::Program& program,
                               const ExecuteOptions& options) {
  ExecuteOutcome outcome;
  const auto refused = [&outcome](int exit_code, std::string reason) {
    ExecuteOutcome o;
    o.exit_code = exit_code;
    o.reason = std::move(reason);
    o.note = outcome.note;
    return o;
  };
  ReplyTiming timing{robot.bus.baud_rate, 0, options.turnaround_us};
  if (auto failure = check_program_for_robot(robot, program, options.from_sample, timing))
    return refused(failure->exit_code, failure->message);

  std::unique_ptr<std::FILE, FileCloser> csv;
  if (!options.log_path.empty()) {
    csv.reset(std::fopen(options.log_path.c_str(), "w"));
    if (!csv) return refused(kExitOutput, "cannot write " + options.log_path + ": " + std::strerror(errno));
  }

  const RealtimeScope realtime(options.realtime_priority);
  outcome.note = realtime.note();
  Bus bus(port, timing, robot.bus.protocol);
  auto report = check_servos(bus, robot, program.body);
  if (!report) return refused(report.error().exit_code, "pre-flight: " + report.error().message);

  const robot::SampledProgram& body = program.body;
  const ReplyTiming measured{timing.baud_rate, report->max_return_delay_us, options.turnaround_us};
  if (cycle_worst_case_us(measured, robot.bus.protocol) > body.period_s * 1e6) {
    char text[200];
    std::snprintf(text, sizeof text,
                  "pre-flight: with the servos' return delay of %d us one cycle needs %.0f us, more than the %.0f us "
                  "period; lower Return Delay Time (address %d)",
                  report->max_return_delay_us, cycle_worst_case_us(measured, robot.bus.protocol), body.period_s * 1e6,
                  robot.bus.protocol == robot::Protocol::v2 ? reg2::kReturnDelayTime : reg::kReturnDelayTime);
    return refused(kExitPreflight, text);
  }
  const robot::ProgramSample& first = body.samples[options.from_sample];
  const double lift_d1 = pen_up_d1_mm(robot, body, report->present.d1_mm);
  const robot::SampledProgram approach =
      plan_approach(robot, report->present, first.q, lift_d1, options.approach_fraction, body.period_s);
  if (auto v = robot::check_program(robot, approach))
    return refused(kExitPreflight, "pre-flight: no safe approach from the present pose: " + v->describe());

  if (options.stop_requested && options.stop_requested->load())
    return refused(kExitInterrupted, "stopped by signal during pre-flight; nothing was written");

  // Torque on, holding the present pose.
  const std::array<bool, kJointCount> all{true, true, true, true};
  std::array<std::int32_t, kJointCount> present{};
  for (std::size_t k = 0; k < kJointCount; ++k) present[k] = report->servos[k].present_tick;
  if (!send_goals(bus, robot, present, approach.samples.front().moving_speed, all))
    return refused(kExitServoSilent, "writing the present pose as goal before torque: serial port I/O error (" +
                                         bus.port_error() + "); torque not enabled");
  // Torque Enable is idempotent: tried three times with pre-flight's patience, also when the
  // status says our WRITE arrived damaged (Checksum Error bit); any other error bit refuses.
  bus.set_turnaround_us(std::max(options.turnaround_us, kTorqueTurnaroundUs));
  for (std::size_t k = 0; k < kJointCount; ++k) {
    const std::uint8_t on = 1;
    const auto id = static_cast<std::uint8_t>(robot.joints[k].servo.id);
    const bool reply = report->servos[k].status_return_level >= 2;
    const auto retry = [&](const auto& r) { return !r || instruction_damaged(robot.bus.protocol, r->error); };
    const std::uint16_t torque = motion_registers(robot.bus.protocol).torque_enable;
    auto r = bus.write(id, torque, std::span(&on, 1), reply);
    for (int attempt = 1; retry(r) && attempt < kTorqueAttempts; ++attempt) r = bus.write(id, torque, std::span(&on, 1), reply);
    if (!r) return refused(kExitServoSilent, "enabling torque: " + r.error().describe());
    if (r->error != 0)
      return refused(kExitServoError, "enabling torque: " + servo_name(robot, k) + " reports " +
                                           describe_status_error(robot.bus.protocol, r->error) +
                                           (k > 0 ? "; torque is on for the servos before it, holding their present pose" : ""));
  }
  bus.set_turnaround_us(options.turnaround_us);

  RunLog log(robot, csv.get(), body.period_s);
  CycleFanout observers;
  observers.add(&log);
  std::unique_ptr<ProgressDisplay> progress;

  StreamOptions stream;
  stream.period_s = body.period_s;
  stream.stop_requested = options.stop_requested;
  stream.silent_reads_limit = options.silent_reads_limit;
  stream.corrupt_reads_limit = options.corrupt_reads_limit;
  stream.max_stall_s = options.max_stall_s;

  log.set_phase("approach");
  stream.sample_label = "approach step";
  StreamResult result = stream_samples(bus, robot, approach.samples, stream, &log);
  StallStats stalls = result.stalls;
  stream.sample_label = "sample";
  if (!result.stop) {
    log.set_phase("program");
    if (options.progress) {
      progress = std::make_unique<ProgressDisplay>(options.progress, options.progress_is_terminal, options.from_sample,
                                                   body.samples.size() - options.from_sample, body.period_s);
      observers.add(progress.get());
    }
    stream.first_sample_index = options.from_sample;
    result = stream_samples(bus, robot, std::span(body.samples).subspan(options.from_sample), stream, &observers);
    stalls.add(result.stalls);
    outcome.samples_streamed = result.samples_sent;
    if (progress) progress->finish();
  }

  if (result.stop) {
    const StopReason& stop = *result.stop;
    outcome.exit_code = stop.exit_code();
    outcome.reason = stop.message;
    std::array<bool, kJointCount> active = all;
    const bool servo_unreliable = stop.kind == StopReason::Kind::servo_silent ||
                                  stop.kind == StopReason::Kind::corrupt_replies || stop.kind == StopReason::Kind::io;
    if (servo_unreliable && stop.joint) active[*stop.joint] = false;
    const HoldResult hold = hold_present(bus, robot, active);
    const auto& held = hold.held;
    outcome.reason += hold_text(hold);
    const bool d1_faulty = stop.joint == std::size_t{0};
    if (d1_faulty) {
      outcome.reason += "; pen not lifted (d1 servo is the faulty one)";
    } else if (!held[0]) {
      outcome.reason += "; pen not lifted (d1 servo did not answer)";
    } else {
      std::array<double, kJointCount> q{};
      for (std::size_t k = 0; k < kJointCount; ++k)
        q[k] = robot::tick_to_joint(robot.joints[k], held[k] ? *held[k] : result.last_goal_tick[k]);
      const robot::JointVector from = robot::JointVector::from_array(q);
      robot::JointVector to = from;
      to.d1_mm = pen_up_d1_mm(robot, body, from.d1_mm);
      robot::SampledProgram lift;
      lift.period_s = body.period_s;
      lift.samples = plan_joint_move(robot, from, to, options.approach_fraction, body.period_s);
      lift.segments.push_back({robot::SegmentKind::lift, -1, 0, lift.samples.size()});
      if (auto v = robot::check_program(robot, lift)) {
        outcome.reason += "; pen not lifted (" + v->describe() + ")";
      } else if (to.d1_mm <= from.d1_mm) {
        outcome.reason += "; pen already up";
      } else {
        StreamOptions lift_stream = stream;
        lift_stream.stop_requested = options.abort_lift;
        lift_stream.first_sample_index = 0;
        lift_stream.sample_label = "lift step";
        lift_stream.active = active;
        if (stop.joint) lift_stream.active[*stop.joint] = false;  // holds where it is
        log.set_phase("lift");
        const StreamResult lifted = stream_samples(bus, robot, lift.samples, lift_stream, &log);
        char text[64];
        std::snprintf(text, sizeof text, "; pen lifted to d1 = %.2f mm", to.d1_mm);
        if (lifted.stop) {
          std::array<bool, kJointCount> still = lift_stream.active;
          const HoldResult again = hold_present(bus, robot, still);
          outcome.reason += "; pen lift stopped: " + lifted.stop->message + (again.sent ? "; held again" : hold_text(again));
        } else {
          outcome.reason += text;
        }
      }
    }
  }
  if (const auto& failure = log.write_failure()) {
    const std::string text = "the log " + options.log_path + " could not be written from " + *failure;
    if (outcome.exit_code == kExitOk) {
      outcome.exit_code = kExitOutput;
      outcome.reason = text + " (the run itself finished)";
    } else {
      outcome.reason += "; " + text;
    }
  }
  outcome.stalls = stalls;
  outcome.max_lateness_us = log.summary().lateness.max_us;
  if (log.summary().cycles > 0) outcome.summary = format_summary(robot, log.summary()) + format_stalls(stalls);
  return outcome;
}

ExecuteOutcome dry_run(const robot::RobotDescription& robot, const formats::Program& program,
                       const ExecuteOptions& options, int baud_rate, std::string& report) {
  const ReplyTiming timing{baud_rate, 0, options.turnaround_us};
  const robot::SampledProgram& body = program.body;
  char line[256];
  std::snprintf(line, sizeof line, "program: %zu samples at %.1f ms (%.2f s), robot '%s'\n", body.samples.size(),
                body.period_s * 1e3, static_cast<double>(body.samples.size()) * body.period_s,
                program.header.robot_name.c_str());
  report += line;
  for (const robot::ProgramSegment& s : body.segments) {
    std::snprintf(line, sizeof line, "  %-8s samples %zu..%zu  t %.2f..%.2f s\n",
                  std::string(robot::segment_kind_name(s.kind)).c_str(), s.first_sample,
                  s.first_sample + s.sample_count - 1, static_cast<double>(s.first_sample) * body.period_s,
                  static_cast<double>(s.first_sample + s.sample_count - 1) * body.period_s);
    report += line;
  }
  const robot::Protocol protocol = robot.bus.protocol;
  const std::size_t sync_bytes = goal_sync_write_bytes(protocol);
  const std::size_t read_bytes = cycle_read_bytes(protocol);
  const double sync_us = wire_time_us(sync_bytes, baud_rate);
  const double read_us = wire_time_us(read_bytes, baud_rate);
  const double worst_us = cycle_worst_case_us(timing, protocol);
  std::snprintf(line, sizeof line,
                "bus per cycle at %d bps (Protocol %s): SYNC_WRITE %zu bytes %.0f us + %s %zu bytes %.0f us + return delay%s; "
                "wire %.1f%% of the %.0f us period; worst case with the %d us turnaround %.1f%%\n",
                baud_rate, robot::protocol_name(protocol), sync_bytes, sync_us,
                protocol == robot::Protocol::v2 ? "SYNC_READ of every servo" : "one READ", read_bytes, read_us,
                protocol == robot::Protocol::v2 ? "s" : "", 100.0 * (sync_us + read_us) / (body.period_s * 1e6),
                body.period_s * 1e6, options.turnaround_us, 100.0 * worst_us / (body.period_s * 1e6));
  report += line;
  if (options.from_sample > 0 && options.from_sample < body.samples.size()) {
    std::snprintf(line, sizeof line, "resume at sample %zu (t = %.2f s), approached pen up\n", options.from_sample,
                  static_cast<double>(options.from_sample) * body.period_s);
    report += line;
    for (const robot::ProgramSegment& seg : body.segments) {
      if (options.from_sample < seg.first_sample || options.from_sample >= seg.first_sample + seg.sample_count) continue;
      std::snprintf(line, sizeof line, "  inside the %s segment starting at sample %zu; %s\n",
                    std::string(robot::segment_kind_name(seg.kind)).c_str(), seg.first_sample,
                    is_rest_sample(body, options.from_sample) ? "at rest there" : "in motion there: refused");
      report += line;
    }
  }
  if (auto failure = check_program_for_robot(robot, program, options.from_sample, timing)) {
    report += "check: FAILED: " + failure->message + "\n";
    ExecuteOutcome outcome;
    outcome.exit_code = failure->exit_code;
    outcome.reason = failure->message;
    return outcome;
  }
  report += "check: fingerprint matches, program within every limit, cycle fits the period\n";
  report += "not checked without the bus: servo models, modes, voltage, temperature, present pose\n";
  return {};
}

}  // namespace scara::executor
