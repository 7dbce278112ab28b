#include "executor/run/executor.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <memory>
#include <optional>

#include "executor/dynamixel/bus.hpp"
#include "executor/dynamixel/control_table.hpp"
#include "executor/run/joint_move.hpp"
#include "executor/run/preflight.hpp"
#include "executor/run/realtime.hpp"
#include "executor/run/run_log.hpp"
#include "executor/run/streamer.hpp"
#include "base/number_text.hpp"
#include "robot/program_check.hpp"
#include "robot/servo_conversion.hpp"

namespace scara::executor {
namespace {

using scara::concat;
using scara::format_fixed;
using scara::left_aligned;
using robot::kJointCount;

constexpr double kUsPerS = 1e6;
constexpr double kMsPerS = 1e3;
// The dry run's segment list: the longest kind name ("approach") fits.
constexpr std::size_t kSegmentNameWidth = 8;

// Torque Enable: tries and reply allowance, pre-flight's (preflight.cpp).
constexpr int kTorqueAttempts = 3;
constexpr int kTorqueTurnaroundUs = 20000;
// Status Return Level 2: every instruction is answered (1 or below: a WRITE gets no status).
constexpr std::uint8_t kStatusReturnAll = 2;

constexpr std::array<bool, kJointCount> kAllServos{true, true, true, true};

// One line of progress before streaming (pre-flight, the approach); like the progress bar, a
// failed write is not worth failing the run.
void progress_line(const ExecuteOptions& options, const std::string& line) {
  if (!options.progress) return;
  std::fputs((line + "\n").c_str(), options.progress);
  std::fflush(options.progress);
}

double duration_s(const robot::SampledProgram& approach, double period_s) {
  return static_cast<double>(approach.samples.size()) * period_s;
}
// The hold's Moving Speed, as a fraction of the joint's velocity limit: a servo already near its
// present position gets there gently.
constexpr double kHoldSpeedFraction = 0.1;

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
    speed[k] = static_cast<std::uint16_t>(std::max(1.0, std::ceil(robot::joint_speed_to_moving_speed(joint, kHoldSpeedFraction * joint.limits.velocity))));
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

// Why a run ended before streaming (pre-flight, torque).
struct Refusal {
  FailureKind kind = FailureKind::preflight_refused;
  std::string reason;
};

ExecuteOutcome refused(Refusal refusal, std::string note = {}) {
  ExecuteOutcome outcome;
  outcome.failure = refusal.kind;
  outcome.reason = std::move(refusal.reason);
  outcome.note = std::move(note);
  return outcome;
}

// One streaming cycle at the servos' measured return delay must fit the period.
std::optional<Refusal> check_cycle_budget(const robot::RobotDescription& robot, const robot::SampledProgram& body,
                                          int max_return_delay_us, int turnaround_us) {
  const ReplyTiming measured{robot.bus.baud_rate, max_return_delay_us, turnaround_us};
  const double cycle_us = cycle_worst_case_us(measured, robot.bus.protocol);
  if (cycle_us <= body.period_s * kUsPerS) return std::nullopt;
  const int address = robot.bus.protocol == robot::Protocol::v2 ? reg2::kReturnDelayTime : reg::kReturnDelayTime;
  return Refusal{FailureKind::preflight_refused,
                 concat("pre-flight: with the servos' return delay of ", std::to_string(max_return_delay_us), " us one cycle needs ",
                        format_fixed(cycle_us, 0), " us, more than the ", format_fixed(body.period_s * kUsPerS, 0),
                        " us period; lower Return Delay Time (address ", std::to_string(address), ")")};
}

// What pre-flight clears the run with: the servos' report and the approach from their pose.
struct Cleared {
  PreflightReport report;
  robot::SampledProgram approach;
};

// Pre-flight on the bus (reads only): the servos, the cycle budget at their return delay, a safe
// approach from the present pose, no stop requested meanwhile.
Expected<Cleared, Refusal> preflight(Bus& bus, const robot::RobotDescription& robot, const robot::SampledProgram& body,
                                     const ExecuteOptions& options) {
  auto report = check_servos(bus, robot, body);
  if (!report) return Unexpected(Refusal{report.error().kind, "pre-flight: " + report.error().message});
  if (auto over = check_cycle_budget(robot, body, report->max_return_delay_us, options.turnaround_us))
    return Unexpected(std::move(*over));
  const robot::ProgramSample& first = body.samples[options.from_sample];
  const double lift_d1 = pen_up_d1_mm(robot, body, report->present.d1_mm);
  const double approach_s = approach_duration_s(robot, report->present, first.q, lift_d1, options.approach_fraction);
  if (!(approach_s <= kMaxApproachS))
    return Unexpected(Refusal{FailureKind::preflight_refused, concat("pre-flight: the approach from the present pose at --approach-fraction ",
                                                     format_fixed(options.approach_fraction, 3), " would take ",
                                                     format_fixed(approach_s, 0), " s, over ", format_fixed(kMaxApproachS, 0),
                                                     " s; raise --approach-fraction")});
  robot::SampledProgram approach =
      plan_approach(robot, report->present, first.q, lift_d1, options.approach_fraction, body.period_s);
  if (auto v = robot::check_program(robot, approach))
    return Unexpected(Refusal{FailureKind::preflight_refused, "pre-flight: no safe approach from the present pose: " + v->describe()});
  if (options.stop_requested && options.stop_requested->load())
    return Unexpected(Refusal{FailureKind::interrupted, "stopped by signal during pre-flight; nothing was written"});
  return Cleared{std::move(*report), std::move(approach)};
}

// Torque Enable of joint k's servo. It is idempotent: tried again, with pre-flight's patience,
// also when the status says our WRITE arrived damaged; any other error refuses.
std::optional<Refusal> enable_torque(Bus& bus, const robot::RobotDescription& robot, const PreflightReport& report,
                                     std::size_t k) {
  const robot::Protocol protocol = robot.bus.protocol;
  const std::uint8_t on = 1;
  const auto id = static_cast<std::uint8_t>(robot.joints[k].servo.id);
  const bool reply = report.servos[k].status_return_level >= kStatusReturnAll;
  const std::uint16_t torque = motion_registers(protocol).torque_enable;
  const auto retry = [&](const auto& r) { return !r || instruction_damaged(protocol, r->error); };
  auto r = bus.write(id, torque, std::span(&on, 1), reply);
  for (int attempt = 1; retry(r) && attempt < kTorqueAttempts; ++attempt) r = bus.write(id, torque, std::span(&on, 1), reply);
  if (!r) return Refusal{FailureKind::servo_silent, "enabling torque: " + r.error().describe()};
  if (r->error == 0) return std::nullopt;
  return Refusal{FailureKind::servo_error, "enabling torque: " + servo_name(robot, k) + " reports " +
                                      describe_status_error(protocol, r->error) +
                                      (k > 0 ? "; torque is on for the servos before it, holding their present pose" : "")};
}

// Torque on, holding the present pose: that pose as the goal first, then Torque Enable servo by servo.
std::optional<Refusal> torque_on(Bus& bus, const robot::RobotDescription& robot, const PreflightReport& report,
                                 const std::array<std::uint16_t, kJointCount>& moving_speed, int turnaround_us) {
  std::array<std::int32_t, kJointCount> present{};
  for (std::size_t k = 0; k < kJointCount; ++k) present[k] = report.servos[k].present_tick;
  if (!send_goals(bus, robot, present, moving_speed, kAllServos))
    return Refusal{FailureKind::io, "writing the present pose as goal before torque: serial port I/O error (" +
                                         bus.port_error() + "); torque not enabled"};
  bus.set_turnaround_us(std::max(turnaround_us, kTorqueTurnaroundUs));
  for (std::size_t k = 0; k < kJointCount; ++k)
    if (auto refusal = enable_torque(bus, robot, report, k)) return refusal;
  bus.set_turnaround_us(turnaround_us);
  return std::nullopt;
}

StreamOptions stream_options(const ExecuteOptions& options, double period_s) {
  StreamOptions stream;
  stream.period_s = period_s;
  stream.stop_requested = options.stop_requested;
  stream.silent_reads_limit = options.silent_reads_limit;
  stream.corrupt_reads_limit = options.corrupt_reads_limit;
  stream.max_stall_s = options.max_stall_s;
  return stream;
}

// What streaming the approach and then the program left.
struct Streamed {
  StreamResult last;                 //!< the approach's, if it stopped; else the program's
  StallStats stalls;                 //!< of both
  std::size_t samples_streamed = 0;  //!< of the program
};

// The approach, then (unless it stopped) the program from options.from_sample, with the progress display.
Streamed stream_approach_and_program(Bus& bus, const robot::RobotDescription& robot, const robot::SampledProgram& body,
                                     const robot::SampledProgram& approach, const ExecuteOptions& options, RunLog& log) {
  StreamOptions stream = stream_options(options, body.period_s);
  log.set_phase("approach");
  stream.sample_label = "approach step";
  CycleFanout approach_observers;
  approach_observers.add(&log);
  std::optional<ProgressDisplay> approach_progress;
  if (options.progress) {
    approach_progress.emplace(options.progress, options.progress_is_terminal, 0, approach.samples.size(), body.period_s,
                              "approach step");
    approach_observers.add(&*approach_progress);
  }
  Streamed streamed;
  streamed.last = stream_samples(bus, robot, approach.samples, stream, &approach_observers);
  streamed.stalls = streamed.last.stalls;
  if (approach_progress) approach_progress->finish();
  if (streamed.last.stop) return streamed;

  log.set_phase("program");
  CycleFanout observers;
  observers.add(&log);
  std::optional<ProgressDisplay> progress;
  if (options.progress) {
    progress.emplace(options.progress, options.progress_is_terminal, options.from_sample,
                     body.samples.size() - options.from_sample, body.period_s);
    observers.add(&*progress);
  }
  stream.sample_label = "sample";
  stream.first_sample_index = options.from_sample;
  streamed.last = stream_samples(bus, robot, std::span(body.samples).subspan(options.from_sample), stream, &observers);
  streamed.stalls.add(streamed.last.stalls);
  streamed.samples_streamed = streamed.last.samples_sent;
  if (progress) progress->finish();
  return streamed;
}

// The approach fraction, or the smallest higher one (up to the limits) that lifts within kMaxLiftS.
double lift_fraction(const robot::RobotDescription& robot, const robot::JointVector& from, const robot::JointVector& to,
                     double approach_fraction) {
  double fraction = approach_fraction;
  while (fraction < 1 && joint_move_duration_s(robot, from, to, fraction) > kMaxLiftS) fraction = std::min(1.0, fraction * 1.25);
  return fraction;
}

// After a stop with the arm held: d1 up to the pen-up height, the faulty servo (if any) left
// where it is; a second signal stops the lift and holds again. The reason's continuation.
std::string lift_pen(Bus& bus, const robot::RobotDescription& robot, const robot::SampledProgram& body,
                     const StopReason& stop, const HoldResult& hold, const std::array<std::int32_t, kJointCount>& last_goal_tick,
                     const std::array<bool, kJointCount>& active, const ExecuteOptions& options, RunLog& log) {
  if (stop.joint == std::size_t{0}) return "; pen not lifted (d1 servo is the faulty one)";
  if (!hold.held[0]) return "; pen not lifted (d1 servo did not answer)";
  std::array<double, kJointCount> q{};
  for (std::size_t k = 0; k < kJointCount; ++k)
    q[k] = robot::tick_to_joint(robot.joints[k], hold.held[k] ? *hold.held[k] : last_goal_tick[k]);
  const robot::JointVector from = robot::JointVector::from_array(q);
  robot::JointVector to = from;
  to.d1_mm = pen_up_d1_mm(robot, body, from.d1_mm);
  robot::SampledProgram lift;
  lift.period_s = body.period_s;
  lift.samples = plan_joint_move(robot, from, to, lift_fraction(robot, from, to, options.approach_fraction), body.period_s);
  lift.segments.push_back({robot::SegmentKind::lift, -1, 0, lift.samples.size()});
  if (auto v = robot::check_program(robot, lift)) return "; pen not lifted (" + v->describe() + ")";
  if (to.d1_mm <= from.d1_mm) return "; pen already up";

  StreamOptions lift_stream = stream_options(options, body.period_s);
  lift_stream.stop_requested = options.abort_lift;
  lift_stream.sample_label = "lift step";
  lift_stream.active = active;
  if (stop.joint) lift_stream.active[*stop.joint] = false;  // holds where it is
  log.set_phase("lift");
  const StreamResult lifted = stream_samples(bus, robot, lift.samples, lift_stream, &log);
  if (lifted.stop) {
    std::array<bool, kJointCount> still = lift_stream.active;
    const HoldResult again = hold_present(bus, robot, still);
    return "; pen lift stopped: " + lifted.stop->message + (again.sent ? "; held again" : hold_text(again));
  }
  return concat("; pen lifted to d1 = ", format_fixed(to.d1_mm, 2), " mm");
}

// The controlled stop: every servo still answering holds its present position (a servo that
// stopped answering or sent garbage is left out), then the pen is lifted. The reason's continuation.
std::string stop_safely(Bus& bus, const robot::RobotDescription& robot, const robot::SampledProgram& body,
                        const StreamResult& stopped, const ExecuteOptions& options, RunLog& log) {
  const StopReason& stop = *stopped.stop;
  std::array<bool, kJointCount> active = kAllServos;
  const bool servo_unreliable = stop.kind == StopReason::Kind::servo_silent ||
                                stop.kind == StopReason::Kind::corrupt_replies || stop.kind == StopReason::Kind::io;
  if (servo_unreliable && stop.joint) active[*stop.joint] = false;
  const HoldResult hold = hold_present(bus, robot, active);
  return hold_text(hold) + lift_pen(bus, robot, body, stop, hold, stopped.last_goal_tick, active, options, log);
}

}  // namespace

ExecuteOutcome execute_program(SerialPort& port, const robot::RobotDescription& robot, const formats::Program& program,
                               const ExecuteOptions& options) {
  const robot::SampledProgram& body = program.body;
  const ReplyTiming timing{robot.bus.baud_rate, 0, options.turnaround_us};
  if (auto failure = check_program_for_robot(robot, program, options.from_sample, timing))
    return refused({failure->kind, failure->message});
  RunLogFile csv;
  if (!options.log_path.empty())
    if (auto problem = csv.open(options.log_path)) return refused({FailureKind::log_unwritable, *problem});

  const RealtimeScope realtime(options.realtime_priority);
  Bus bus(port, timing, robot.bus.protocol);
  progress_line(options, concat("pre-flight: reading the ", std::to_string(kJointCount),
                                " servos (model, mode, limits, voltage, temperature, errors, present pose)"));
  auto cleared = preflight(bus, robot, body, options);
  if (!cleared) return refused(cleared.error(), realtime.note());
  progress_line(options, concat("pre-flight passed; approach: ", format_fixed(duration_s(cleared->approach, body.period_s), 1),
                                " s from the present pose to sample ", std::to_string(options.from_sample), " with the pen up"));
  if (csv.get())
    if (auto problem = csv.start()) return refused({FailureKind::log_unwritable, *problem}, realtime.note());
  if (auto refusal = torque_on(bus, robot, cleared->report, cleared->approach.samples.front().moving_speed, options.turnaround_us))
    return refused(std::move(*refusal), realtime.note());

  RunLog log(robot, csv.get(), body.period_s);
  const Streamed streamed = stream_approach_and_program(bus, robot, body, cleared->approach, options, log);
  const std::optional<StopReason>& stop = streamed.last.stop;
  std::optional<FailureKind> failed = stop ? std::optional(stop->kind) : std::nullopt;
  std::string reason = stop ? stop->message + stop_safely(bus, robot, body, streamed.last, options, log) : std::string();
  if (const auto& failure = log.write_failure()) {
    const std::string text = "the log " + options.log_path + " could not be written from " + *failure;
    if (!failed) {
      failed = FailureKind::log_unwritable;
      reason = text + " (the run itself finished)";
    } else {
      reason += "; " + text;
    }
  }
  const RunSummary summary = log.summary();
  return ExecuteOutcome{
      .failure = failed,
      .reason = std::move(reason),
      .summary = summary.cycles > 0 ? format_summary(summary) + format_stalls(streamed.stalls) : std::string(),
      .samples_streamed = streamed.samples_streamed,
      .stalls = streamed.stalls,
      .max_lateness_us = summary.lateness.max_us,
      .note = realtime.note(),
  };
}

ExecuteOutcome dry_run(const robot::RobotDescription& robot, const formats::Program& program,
                       const ExecuteOptions& options, int baud_rate, std::string& report) {
  const ReplyTiming timing{baud_rate, 0, options.turnaround_us};
  const robot::SampledProgram& body = program.body;
  const auto at_s = [&](std::size_t sample) { return format_fixed(static_cast<double>(sample) * body.period_s, 2); };
  if (options.from_sample < body.samples.size()) {
    // The approach is planned at run time from the present pose: its longest, from the pose
    // within the limits farthest from the first sample, joint by joint.
    const robot::ProgramSample& first = body.samples[options.from_sample];
    const std::array<double, kJointCount> target = first.q.as_array();
    std::array<double, kJointCount> farthest{};
    for (std::size_t k = 0; k < kJointCount; ++k) {
      const robot::JointLimits& limits = robot.joints[k].limits;
      farthest[k] = std::abs(limits.min - target[k]) > std::abs(limits.max - target[k]) ? limits.min : limits.max;
    }
    const robot::JointVector from{farthest[0], farthest[1], farthest[2], farthest[3]};
    const double longest_s =
        approach_duration_s(robot, from, first.q, pen_up_d1_mm(robot, body, from.d1_mm), options.approach_fraction);
    report += concat("approach: before sample ", std::to_string(options.from_sample), ", pen up, from the present pose at --approach-fraction ",
                     format_fixed(options.approach_fraction, 2), ": at most ", format_fixed(longest_s, 1),
                     " s (from the farthest pose within the limits)\n");
  }
  report += concat("program: ", std::to_string(body.samples.size()), " samples at ", format_fixed(body.period_s * kMsPerS, 1),
                   " ms (", at_s(body.samples.size()), " s), robot '", program.header.robot_name, "'\n");
  for (const robot::ProgramSegment& s : body.segments) {
    const std::size_t last = s.first_sample + s.sample_count - 1;
    report += concat("  ", left_aligned(robot::segment_kind_name(s.kind), kSegmentNameWidth), " samples ",
                     std::to_string(s.first_sample), "..", std::to_string(last), "  t ", at_s(s.first_sample), "..", at_s(last), " s\n");
  }
  const robot::Protocol protocol = robot.bus.protocol;
  const bool v2 = protocol == robot::Protocol::v2;
  const std::size_t sync_bytes = goal_sync_write_bytes(protocol);
  const std::size_t read_bytes = cycle_read_bytes(protocol);
  const double sync_us = wire_time_us(sync_bytes, baud_rate);
  const double read_us = wire_time_us(read_bytes, baud_rate);
  const double period_us = body.period_s * kUsPerS;
  const double worst_us = cycle_worst_case_us(timing, protocol);
  report += concat("bus per cycle at ", std::to_string(baud_rate), " bps (Protocol ", robot::protocol_name(protocol),
                   "): SYNC_WRITE ", std::to_string(sync_bytes), " bytes ", format_fixed(sync_us, 0), " us + ",
                   v2 ? "SYNC_READ of every servo" : "one READ", " ", std::to_string(read_bytes), " bytes ", format_fixed(read_us, 0),
                   " us + return delay", v2 ? "s" : "", "; wire ", format_fixed(100.0 * (sync_us + read_us) / period_us, 1),
                   "% of the ", format_fixed(period_us, 0), " us period; worst case with the ", std::to_string(options.turnaround_us),
                   " us turnaround ", format_fixed(100.0 * worst_us / period_us, 1), "%\n");
  if (options.from_sample > 0 && options.from_sample < body.samples.size()) {
    report += concat("resume at sample ", std::to_string(options.from_sample), " (t = ", at_s(options.from_sample),
                     " s), approached pen up\n");
    for (const robot::ProgramSegment& seg : body.segments) {
      if (options.from_sample < seg.first_sample || options.from_sample >= seg.first_sample + seg.sample_count) continue;
      report += concat("  inside the ", robot::segment_kind_name(seg.kind), " segment starting at sample ",
                       std::to_string(seg.first_sample), "; ",
                       is_rest_sample(body, options.from_sample) ? "at rest there" : "in motion there: refused", "\n");
    }
  }
  if (auto failure = check_program_for_robot(robot, program, options.from_sample, timing)) {
    report += "check: FAILED: " + failure->message + "\n";
    ExecuteOutcome outcome;
    outcome.failure = failure->kind;
    outcome.reason = failure->message;
    return outcome;
  }
  report += "check: fingerprint matches, program within every limit, cycle fits the period\n";
  report += "not checked without the bus: servo models, modes, voltage, temperature, present pose\n";
  return {};
}

}  // namespace scara::executor
