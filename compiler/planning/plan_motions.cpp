#include "compiler/planning/plan_motions.hpp"

#include <cmath>

#include "compiler/planning/draw_path.hpp"
#include "compiler/planning/failure.hpp"
#include "robot/kinematics.hpp"
#include "robot/program_check.hpp"

namespace scara::compiler {
namespace {

using geometry::PointMm;
using robot::JointVector;
using robot::SegmentKind;

// Grid spacing of the time-optimal parameterization along drawn paths, mm.
constexpr double kGridStepMm = 0.05;
constexpr int kLimitRetries = 8;
// Each retry plans with this share of the previous attempt's limits.
constexpr double kRetryLimitFactor = 0.98;
// Half of tol is left to simplification upstream; corner blending may use the other half.
constexpr double kBlendShareOfTol = 0.5;
// The program's clearance stretch is feed x period (the farthest a ring's first or last drawn
// sample lies from its start point: the tool's speed while drawing is at most the feed) plus
// this, mm, for rounding; the pen-up moves keep the revolute joints at rest below the clearance.
constexpr double kClearanceStretchMm = 0.01;
// The stretch is written to the program with 6 decimals.
constexpr double kStretchStepsPerMm = 1e6;

JointVector at_z(JointVector q, double z) {
  q.d1_mm = z;
  return q;
}

// Joints at every ring's seam (d1 at travel z), or the failure naming the first unreachable one.
Expected<std::vector<JointVector>, PlanFailure> seam_joints(const robot::RobotDescription& robot, const Toolpath& toolpath) {
  std::vector<JointVector> out;
  for (const ToolpathRing& tr : toolpath.rings) {
    const PointMm& at = tr.points[0];
    auto q = robot::inverse_kinematics(robot, {at.x_mm, at.y_mm, toolpath.travel_z_mm, tr.phi_rad}, tr.elbow);
    if (!q) {
      PlanFailure f = plan_failure(PlanFailure::Kind::unreachable, "the seam is not reachable", tr.ring,
                                   static_cast<int>(tr.seam_index), at);
      f.ik = q.error();
      return Unexpected(f);
    }
    out.push_back(*q);
  }
  return out;
}

// Every ring starts on a sample: its samples then depend on its own motions only. The pen-up
// move before it holds its peak longer, the first plunge starts later. Samples 0 and 1 hold the
// start (the approach), so the motions begin at one period.
void schedule(std::vector<Motion>& motions, double period_s) {
  double t = period_s;
  for (std::size_t i = 0; i < motions.size(); ++i) {
    Motion& m = motions[i];
    if (i > 0 && m.is_draw() && !motions[i - 1].is_draw()) {
      const double aligned = std::ceil(t / period_s) * period_s;
      Motion& before = motions[i - 1];
      if (before.penup) {
        before.penup->duration_s += aligned - t;
        before.duration_s += aligned - t;
      } else {
        before.start_s += aligned - t;
      }
      t = aligned;
    }
    m.start_s = t;
    t += m.duration_s;
  }
}

// The motions under `lim`, scheduled.
Expected<std::vector<Motion>, PlanFailure> build_motions(const robot::RobotDescription& robot, const Toolpath& toolpath,
                                                         const std::vector<JointVector>& seam_q,
                                                         const std::vector<std::optional<OverDrawn>>& over_drawn,
                                                         const PenHeightsMm& pen, const PlanOptions& options,
                                                         const MotionLimits& lim) {
  std::vector<Motion> motions;
  const double draw_z = toolpath.draw_z_mm;
  const PenUpHeights heights = penup_move_heights(pen);
  const double blend_tol = kBlendShareOfTol * options.tol_mm;
  JointVector q = at_z(seam_q.front(), draw_z);
  motions.push_back(joint_line_motion(SegmentKind::plunge, toolpath.rings.front().ring, seam_q.front(), q, lim));
  for (std::size_t k = 0; k < toolpath.rings.size(); ++k) {
    const ToolpathRing& tr = toolpath.rings[k];
    if (k > 0) {
      const JointVector seam_down = at_z(seam_q[k], draw_z);
      motions.push_back(penup_motion(toolpath.rings[k - 1].ring, tr.ring, q, seam_down, heights, over_drawn[k - 1],
                                     !options.low_travel, lim));
      q = seam_down;
    }
    for (const PathRun& run : draw_runs(tr.points, options.corners == CornerMode::blend, blend_tol, tr.open)) {
      auto m = draw_run_motion(robot, run, tr.ring, tr.phi_rad, tr.elbow, draw_z, q, lim, options.feed_mm_s, kGridStepMm);
      if (!m) {
        PlanFailure f = m.error();
        // Name the vertex in the input ring rather than in the ring as drawn.
        if (f.point >= 0)
          f.point = static_cast<int>(tr.reversed ? tr.points.size() - 1 - static_cast<std::size_t>(f.point)
                                                 : (static_cast<std::size_t>(f.point) + tr.seam_index) % tr.points.size());
        return Unexpected(f);
      }
      q = m->end_joints();
      m->seam_index = tr.seam_index;
      m->ring_size = tr.points.size();
      m->reversed = tr.reversed;
      motions.push_back(std::move(*m));
    }
  }
  const double end_z = options.low_travel ? heights.clearance_z_mm : toolpath.travel_z_mm;
  motions.push_back(joint_line_motion(SegmentKind::lift, toolpath.rings.back().ring, q, at_z(q, end_z), lim));
  schedule(motions, options.period_s);
  return motions;
}

// A ring drawn in less than one sample period has at most one pen-down sample (its start, as
// every ring starts on a sample): it would not appear on the paper; refused, not dropped.
std::optional<PlanFailure> undrawn_ring(const Toolpath& tp, const robot::SampledProgram& program) {
  std::vector<std::size_t> samples(tp.rings.size(), 0);
  for (const robot::ProgramSegment& seg : program.segments)
    if (seg.kind == SegmentKind::draw) samples[static_cast<std::size_t>(seg.ring)] += seg.sample_count;
  for (const ToolpathRing& r : tp.rings)
    if (samples[static_cast<std::size_t>(r.ring)] < 2)
      return plan_failure(PlanFailure::Kind::bad_input,
                          "the ring is drawn in less than one sample period; it would not appear in the program", r.ring,
                          static_cast<int>(r.seam_index), r.points[0]);
  return std::nullopt;
}

}  // namespace

PlanFailure validation_failure(const robot::ProgramViolation& violation, const SampleTrace& trace, std::string message) {
  // The violation names the pen-up move of a clearance failure.
  PlanFailure f = violation.kind == robot::ProgramViolation::Kind::below_clearance
                      ? plan_failure(PlanFailure::Kind::validation, "", -1, -1, trace.intended)
                      : plan_failure(PlanFailure::Kind::validation, std::move(message), trace.ring, trace.vertex, trace.intended);
  f.violation = violation;
  return f;
}

double first_plunge_and_last_lift_s(const PenHeightsMm& pen, const PlanOptions& options, const MotionLimits& limits) {
  const double end_z = options.low_travel ? penup_move_heights(pen).clearance_z_mm : pen.travel_z_mm;
  return joint_line_motion(SegmentKind::plunge, -1, {pen.travel_z_mm, 0, 0, 0}, {pen.draw_z_mm, 0, 0, 0}, limits).duration_s +
         joint_line_motion(SegmentKind::lift, -1, {pen.draw_z_mm, 0, 0, 0}, {end_z, 0, 0, 0}, limits).duration_s;
}

Expected<PlannedMotions, PlanFailure> plan_motions(const robot::RobotDescription& robot, const Toolpath& toolpath,
                                                   const std::vector<std::optional<OverDrawn>>& over_drawn,
                                                   const PenHeightsMm& pen, const PlanOptions& options) {
  auto seam_q = seam_joints(robot, toolpath);
  if (!seam_q) return Unexpected(seam_q.error());
  const robot::PenClearance clearance{
      .d1_mm = pen.clearance_z_mm(),
      .stretch_mm = std::round((options.feed_mm_s * options.period_s + kClearanceStretchMm) * kStretchStepsPerMm) /
                    kStretchStepsPerMm};
  double limit_scale = kFirstLimitScale;
  for (int attempt = 0;; ++attempt, limit_scale *= kRetryLimitFactor) {
    auto motions = build_motions(robot, toolpath, *seam_q, over_drawn, pen, options, scaled_limits(robot, limit_scale));
    if (!motions) return Unexpected(motions.error());
    auto s = sample_motions(robot, *motions, options.period_s);
    if (!s) return Unexpected(s.error());
    s->program.clearance = clearance;
    if (auto f = undrawn_ring(toolpath, s->program)) return Unexpected(*f);
    const auto violation = robot::check_program(robot, s->program);
    if (!violation) return PlannedMotions{std::move(*s), std::move(*motions), limit_scale};
    const bool dynamic = violation->kind == robot::ProgramViolation::Kind::velocity ||
                         violation->kind == robot::ProgramViolation::Kind::acceleration;
    if (!dynamic || attempt == kLimitRetries)
      return Unexpected(validation_failure(*violation, s->trace[violation->sample], "the sampled program breaks a limit"));
  }
}

}  // namespace scara::compiler
