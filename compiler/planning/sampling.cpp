#include "compiler/planning/sampling.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "compiler/planning/failure.hpp"
#include "robot/kinematics.hpp"
#include "robot/servo_conversion.hpp"

namespace scara::compiler {

using robot::SegmentKind;

namespace {
// A quotient that should be an integer can land a hair above it; this keeps exact values exact
// under ceil.
constexpr double kCeilSlack = 1e-9;
constexpr double kMaxMovingSpeed = std::numeric_limits<std::uint16_t>::max();
}  // namespace

std::uint16_t moving_speed_for(const robot::JointDescription& joint, std::int64_t tick_a, std::int64_t tick_b,
                               double period_s) {
  const double speed = std::abs(robot::tick_to_joint(joint, tick_b) - robot::tick_to_joint(joint, tick_a)) / period_s;
  const double units = std::ceil(robot::joint_speed_to_moving_speed(joint, speed) - kCeilSlack);
  return static_cast<std::uint16_t>(std::clamp(units, 1.0, kMaxMovingSpeed));
}

void assign_moving_speeds(const robot::RobotDescription& robot, robot::SampledProgram& program) {
  auto& samples = program.samples;
  for (std::size_t k = 0; k < samples.size(); ++k)
    for (std::size_t j = 0; j < robot::kJointCount; ++j) {
      if (k == 0) {
        samples[k].moving_speed[j] = 1;
        continue;
      }
      const robot::ProgramSample& previous = samples[k - 1];
      // An unchanged goal keeps the previous speed: a servo still catching up should not crawl.
      samples[k].moving_speed[j] =
          samples[k].goal_tick[j] == previous.goal_tick[j]
              ? previous.moving_speed[j]
              : moving_speed_for(robot.joints[j], previous.goal_tick[j], samples[k].goal_tick[j], program.period_s);
    }
}

Expected<SampledMotions, PlanFailure> sample_motions(const robot::RobotDescription& robot,
                                                     const std::vector<Motion>& motions, double period_s) {
  SampledMotions out;
  robot::SampledProgram& prog = out.program;
  prog.period_s = period_s;
  if (motions.empty()) return out;
  const double end_s = motions.back().start_s + motions.back().duration_s;
  const auto last_moving = static_cast<std::size_t>(std::ceil(end_s / period_s - kCeilSlack));
  const std::size_t count = std::max<std::size_t>(last_moving, 1) + 2;
  prog.samples.reserve(count);
  out.trace.reserve(count);
  std::size_t m = 0;
  for (std::size_t k = 0; k < count; ++k) {
    const double t = static_cast<double>(k) * period_s;
    robot::ProgramSample sample;
    sample.t_s = t;
    SampleTrace trace;
    SegmentKind kind = SegmentKind::approach;
    robot::JointVector q;
    if (k <= 1) {
      q = motions.front().start_joints();
    } else {
      while (m + 1 < motions.size() && t >= motions[m].start_s + motions[m].duration_s) ++m;
      const Motion& motion = motions[m];
      kind = motion.kind_at(t - motion.start_s);
      trace.motion = m;
      trace.ring = motion.ring;
      auto joints = motion.joints_at(robot, t - motion.start_s);
      if (!joints) {
        const geometry::PointMm p = motion.is_draw() ? motion.point_at(t - motion.start_s) : geometry::PointMm{};
        PlanFailure f = plan_failure(PlanFailure::Kind::unreachable, "", motion.ring, -1, p);
        f.ik = joints.error();
        f.message = "sample " + std::to_string(k) + " is not reachable";
        return Unexpected(f);
      }
      q = *joints;
      if (motion.is_draw()) {
        int piece = 0;
        trace.intended = motion.point_at(t - motion.start_s, nullptr, &piece);
        trace.vertex = motion.input_vertex(piece);
      }
    }
    sample.q = q;
    sample.pen_down = kind == SegmentKind::draw;
    if (!sample.pen_down) {
      const robot::ToolPose fk = robot::forward_kinematics(robot.links, q);
      trace.intended = {fk.x_mm, fk.y_mm};
    }
    for (std::size_t j = 0; j < robot::kJointCount; ++j) {
      const std::int64_t tick = robot::joint_to_tick(robot.joints[j], q.as_array()[j]).tick;
      sample.goal_tick[j] = static_cast<std::int32_t>(std::clamp<std::int64_t>(tick, INT32_MIN, INT32_MAX));
    }
    // Segments: consecutive samples of one kind and ring.
    const int ring = kind == SegmentKind::draw ? trace.ring : -1;  // the program names rings of draws only
    if (prog.segments.empty() || prog.segments.back().kind != kind || prog.segments.back().ring != ring)
      prog.segments.push_back({.kind = kind, .ring = ring, .first_sample = k, .sample_count = 0});
    ++prog.segments.back().sample_count;
    prog.samples.push_back(sample);
    out.trace.push_back(trace);
  }
  assign_moving_speeds(robot, prog);
  return out;
}

}  // namespace scara::compiler
