#include "robot/program_check.hpp"

#include <cmath>
#include <sstream>

#include "robot/kinematics.hpp"
#include "robot/servo_conversion.hpp"
#include "base/number_text.hpp"
#include "robot/units.hpp"

namespace scara::robot {
namespace {

using Kind = ProgramViolation::Kind;

ProgramViolation violation(Kind kind, std::size_t sample, JointId joint = JointId::d1, double value = 0,
                           double limit = 0) {
  return {kind, sample, joint, value, limit};
}

// A goal is the floor or the ceiling of the planned value's exact tick: nearest rounding, or the
// neighbour a quantization-aware planner picks because its forward kinematics land closer.
constexpr double kTickSlack = 1.0 + 1e-6;

std::optional<ProgramViolation> check_sample(const RobotDescription& robot, const ProgramSample& s, std::size_t i) {
  const auto q = s.q.as_array();
  for (std::size_t k = 0; k < kJointCount; ++k) {
    const JointId j = static_cast<JointId>(k);
    const JointDescription& joint = robot.joints[k];
    if (!std::isfinite(q[k])) return violation(Kind::not_finite, i, j, q[k]);
    if (q[k] < joint.limits.min) return violation(Kind::joint_limit, i, j, q[k], joint.limits.min);
    if (q[k] > joint.limits.max) return violation(Kind::joint_limit, i, j, q[k], joint.limits.max);
    const std::int64_t tick = s.goal_tick[k];
    if (!servo_tick_range(joint.servo).contains(tick)) {
      const TickRange r = servo_tick_range(joint.servo);
      return violation(Kind::tick_range, i, j, static_cast<double>(tick),
                       static_cast<double>(tick < r.min_tick ? r.min_tick : r.max_tick));
    }
    const double tick_value = tick_to_joint(joint, tick);
    if (tick_value < joint.limits.min - 1e-12 || tick_value > joint.limits.max + 1e-12) {
      const double bound = tick_value < joint.limits.min ? joint.limits.min : joint.limits.max;
      return violation(Kind::tick_range, i, j, static_cast<double>(tick), joint_to_tick(joint, bound).exact_tick);
    }
    const double exact = joint_to_tick(joint, q[k]).exact_tick;
    if (std::abs(static_cast<double>(tick) - exact) > kTickSlack)
      return violation(Kind::tick_mismatch, i, j, static_cast<double>(tick), exact);
    const std::uint16_t speed = s.moving_speed[k];
    if (speed == 0 || speed > joint.servo.model->moving_speed_max)
      return violation(Kind::moving_speed, i, j, speed, speed == 0 ? 1 : joint.servo.model->moving_speed_max);
  }
  return std::nullopt;
}

std::optional<ProgramViolation> check_segments(const SampledProgram& p) {
  std::size_t next = 0;
  for (const ProgramSegment& seg : p.segments) {
    if (seg.first_sample != next || seg.sample_count == 0) return violation(Kind::segments, seg.first_sample);
    for (std::size_t i = seg.first_sample; i < seg.first_sample + seg.sample_count && i < p.samples.size(); ++i) {
      // A draw segment's first sample is where the pen has just landed; its samples are all pen down.
      const bool drawing = seg.kind == SegmentKind::draw;
      if (p.samples[i].pen_down != drawing) return violation(Kind::pen_down_off_draw, i);
    }
    next += seg.sample_count;
  }
  if (next != p.samples.size()) return violation(Kind::segments, next);
  return std::nullopt;
}

// Pen-up samples below the clearance must be above the end of the draw segment before them or
// the start of the one after them (segments already cover the samples in order).
std::optional<ProgramViolation> check_clearance(const RobotDescription& robot, const SampledProgram& p) {
  const PenClearance& c = *p.clearance;
  const auto xy = [&](std::size_t i) {
    const ToolPose pose = forward_kinematics(robot.links, p.samples[i].q);
    return std::array<double, 2>{pose.x_mm, pose.y_mm};
  };
  const auto near = [&](std::size_t i, std::optional<std::size_t> anchor) {
    if (!anchor) return false;
    const auto a = xy(i), b = xy(*anchor);
    return std::hypot(a[0] - b[0], a[1] - b[1]) <= c.stretch_mm;
  };
  std::optional<std::size_t> last_drawn;  // last sample of the previous draw segment
  int ring_before = -1;
  for (std::size_t s = 0; s < p.segments.size(); ++s) {
    const ProgramSegment& seg = p.segments[s];
    if (seg.kind == SegmentKind::draw) {
      last_drawn = seg.first_sample + seg.sample_count - 1;
      ring_before = seg.ring;
      continue;
    }
    std::optional<std::size_t> next_drawn;
    int ring_after = -1;
    for (std::size_t t = s + 1; t < p.segments.size(); ++t)
      if (p.segments[t].kind == SegmentKind::draw) {
        next_drawn = p.segments[t].first_sample;
        ring_after = p.segments[t].ring;
        break;
      }
    for (std::size_t i = seg.first_sample; i < seg.first_sample + seg.sample_count; ++i) {
      const double d1 = p.samples[i].q.d1_mm;
      if (d1 >= c.d1_mm - 1e-9 || near(i, last_drawn) || near(i, next_drawn)) continue;
      ProgramViolation v = violation(Kind::below_clearance, i, JointId::d1, d1, c.d1_mm);
      v.ring_before = ring_before;
      v.ring_after = ring_after;
      return v;
    }
  }
  return std::nullopt;
}

}  // namespace

std::optional<ProgramViolation> check_program(const RobotDescription& robot, const SampledProgram& p,
                                              const ProgramCheckOptions& options) {
  if (p.samples.empty()) return violation(Kind::empty, 0);
  if (!std::isfinite(p.period_s) || !(p.period_s > 0)) return violation(Kind::bad_period, 0, JointId::d1, p.period_s);
  const double dt = p.period_s;
  const double slack = 1.0 + options.limit_tolerance;
  for (std::size_t i = 0; i < p.samples.size(); ++i) {
    const double expected_t = static_cast<double>(i) * dt;
    if (!(std::abs(p.samples[i].t_s - expected_t) <= 1e-9 + 1e-12 * expected_t))
      return violation(Kind::bad_time, i, JointId::d1, p.samples[i].t_s, expected_t);
    if (auto v = check_sample(robot, p.samples[i], i)) return v;
  }
  if (auto v = check_segments(p)) return v;

  const std::size_t n = p.samples.size();
  for (std::size_t k = 0; k < kJointCount; ++k) {
    const JointId j = static_cast<JointId>(k);
    const JointDescription& joint = robot.joints[k];
    const double v_max = joint.limits.velocity * slack;
    const double a_max = joint.limits.acceleration * slack;
    const double tick_step = joint_units_per_tick(joint);
    // Moving Speed may carry the servo one tick per period beyond the velocity limit.
    const double speed_max_units = std::ceil(joint_speed_to_moving_speed(joint, v_max + tick_step / dt));
    for (std::size_t i = 0; i < n; ++i)
      if (p.samples[i].moving_speed[k] > speed_max_units)
        return violation(Kind::moving_speed, i, j, p.samples[i].moving_speed[k], speed_max_units);
    for (std::size_t i = 0; i + 1 < n; ++i) {
      const double v = (p.samples[i + 1].q[j] - p.samples[i].q[j]) / dt;
      if (std::abs(v) > v_max) return violation(Kind::velocity, i, j, v, v_max);
      const double tick_v = (tick_to_joint(joint, p.samples[i + 1].goal_tick[k]) - tick_to_joint(joint, p.samples[i].goal_tick[k])) / dt;
      if (std::abs(tick_v) > v_max + tick_step / dt) return violation(Kind::velocity, i, j, tick_v, v_max + tick_step / dt);
      if (i + 2 < n) {
        const double a = (p.samples[i + 2].q[j] - 2 * p.samples[i + 1].q[j] + p.samples[i].q[j]) / (dt * dt);
        if (std::abs(a) > a_max) return violation(Kind::acceleration, i + 1, j, a, a_max);
      }
    }
    // At rest at both ends: the first two and the last two samples coincide.
    if (n >= 2) {
      if (p.samples[0].q[j] != p.samples[1].q[j]) return violation(Kind::not_at_rest, 0, j);
      if (p.samples[n - 1].q[j] != p.samples[n - 2].q[j]) return violation(Kind::not_at_rest, n - 1, j);
    }
  }
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const ProgramSample& a = p.samples[i];
    const ProgramSample& b = p.samples[i + 1];
    if (a.pen_down && b.pen_down && ((a.q.theta3_rad > 0 && b.q.theta3_rad < 0) || (a.q.theta3_rad < 0 && b.q.theta3_rad > 0)))
      return violation(Kind::elbow_flip_pen_down, i + 1, JointId::theta3, b.q.theta3_rad, 0);
  }
  if (p.clearance) return check_clearance(robot, p);
  return std::nullopt;
}

std::string ProgramViolation::describe() const {
  const double to_display = joint_display_scale(joint);
  const std::string_view unit = joint_display_unit(joint);
  std::ostringstream out;
  out.precision(6);
  out << "sample " << sample << ": ";
  const std::string name(joint_name(joint));
  switch (kind) {
    case Kind::empty: out << "the program has no samples"; break;
    case Kind::bad_period: out << "the sample period " << value << " s is not a positive number"; break;
    case Kind::bad_time:  // shortest round-trip digits: two different times never print alike
      out << "t = " << format_shortest(value) << " s, expected " << format_shortest(limit) << " s (index times period)";
      break;
    case Kind::not_finite: out << name << " is not a finite number"; break;
    case Kind::segments: out << "segments do not cover the samples in order from here"; break;
    case Kind::joint_limit:
      out << name << " = " << value * to_display << ' ' << unit << " is " << (value > limit ? "above its maximum " : "below its minimum ")
          << limit * to_display << ' ' << unit;
      break;
    case Kind::tick_range: out << name << " goal tick " << value << " is outside the allowed ticks (bound " << limit << ")"; break;
    case Kind::tick_mismatch: out << name << " goal tick " << value << " does not quantize the planned value (tick " << limit << ")"; break;
    case Kind::velocity:
      out << name << " velocity " << value * to_display << ' ' << unit << "/s exceeds the limit " << limit * to_display << ' ' << unit << "/s";
      break;
    case Kind::acceleration:
      out << name << " acceleration " << value * to_display << ' ' << unit << "/s2 exceeds the limit " << limit * to_display << ' '
          << unit << "/s2";
      break;
    case Kind::moving_speed: out << name << " Moving Speed " << value << " is outside 1.." << limit; break;
    case Kind::not_at_rest: out << name << " is not at rest (the program must start and end with two equal samples)"; break;
    case Kind::pen_down_off_draw: out << "the pen state does not match the segment (pen down only in draw segments)"; break;
    case Kind::elbow_flip_pen_down: out << "the elbow flips (theta3 changes sign) while the pen is down"; break;
    case Kind::below_clearance:
      out << "in "
          << (ring_before >= 0 && ring_after >= 0 ? "the pen-up move from ring " + std::to_string(ring_before) + " to ring " + std::to_string(ring_after)
              : ring_before >= 0                  ? "the last lift, after ring " + std::to_string(ring_before)
              : ring_after >= 0                   ? "the first plunge, before ring " + std::to_string(ring_after)
                                                  : std::string("a program without draw segments"))
          << ", d1 = " << value << " mm is below the clearance height " << limit
          << " mm farther than the stretch from the nearest drawn samples";
      break;
  }
  return out.str();
}

}  // namespace scara::robot
