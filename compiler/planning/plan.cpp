#include "compiler/planning/plan.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "compiler/planning/draw_path.hpp"
#include "compiler/planning/failure.hpp"
#include "compiler/planning/over_drawn.hpp"
#include "compiler/planning/pen_heights.hpp"
#include "compiler/planning/penup_costs.hpp"
#include "compiler/planning/program_figures.hpp"
#include "compiler/planning/ring_pose.hpp"
#include "compiler/planning/sampling.hpp"
#include "compiler/planning/tick_choice.hpp"
#include "compiler/planning/trajectory.hpp"
#include "formats/number_text.hpp"
#include "compiler/toolpath/ordering.hpp"
#include "compiler/toolpath/placement.hpp"
#include "geometry/offset.hpp"

namespace scara::compiler {
namespace {

using geometry::PointMm;
using robot::JointVector;
using robot::SegmentKind;
constexpr double kRadToDeg = 180.0 / std::numbers::pi;

// Grid spacing of the time-optimal parameterization along drawn paths, mm.
constexpr double kGridStepMm = 0.05;
// Share of the joint velocity and acceleration limits planned at first; the sampled program is
// checked and, if a finite difference still exceeds a limit, re-planned with 2 % less.
constexpr double kFirstLimitScale = 0.995;
constexpr std::int64_t kMaxSamples = 2'000'000;  // 5.5 h at 10 ms; no drawing comes near
constexpr int kLimitRetries = 8;
// Seam candidates per ring (vertex 0, the input seam, always among them).
constexpr std::size_t kSeamCandidates = 24;
// The program's clearance stretch is feed x period (the farthest a ring's first or last drawn
// sample lies from its start point: the tool's speed while drawing is at most the feed) plus
// this, mm, for rounding; the pen-up moves keep the revolute joints at rest below the clearance.
constexpr double kClearanceStretchMm = 0.01;
// The pen-up moves aim this far above the clearance height the program states, mm.
constexpr double kClearanceAimMm = 1e-6;

PlanFailure failure(PlanFailure::Kind kind, std::string message, int ring = -1, int point = -1, PointMm at = {}) {
  return plan_failure(kind, std::move(message), ring, point, at);
}

// Input rings, numbered: shapes in order, each outer ring then its holes.
std::vector<std::vector<PointMm>> flatten(const std::vector<geometry::ShapeMm>& shapes) {
  std::vector<std::vector<PointMm>> rings;
  for (const geometry::ShapeMm& s : shapes) {
    rings.push_back(s.outer.points);
    for (const geometry::RingMm& h : s.holes) rings.push_back(h.points);
  }
  return rings;
}

std::optional<PlanFailure> check_options(const PlanOptions& o, const robot::RobotDescription& robot, const PenHeightsMm& pen) {
  auto bad = [](std::string m) { return failure(PlanFailure::Kind::bad_option, std::move(m)); };
  if (!(o.feed_mm_s > 0) || !std::isfinite(o.feed_mm_s)) return bad("feed must be a positive number of mm/s");
  if (!(o.tol_mm > 0) || !std::isfinite(o.tol_mm)) return bad("tol must be a positive number of mm");
  if (!(o.period_s > 0) || !std::isfinite(o.period_s)) return bad("period must be a positive number of ms");
  if (!(o.scale > 0) || !std::isfinite(o.scale)) return bad("scale must be positive");
  if (!(o.tool_radius_mm >= 0)) return bad("tool radius must be >= 0 mm");
  const robot::JointLimits& d1 = robot.joint(robot::JointId::d1).limits;
  for (auto [name, z] : {std::pair{"draw z", pen.draw_z_mm}, std::pair{"travel z", pen.travel_z_mm}})
    if (!(z >= d1.min && z <= d1.max))
      return bad(std::string(name) + " " + formats::format_fixed(z, 3) + " mm is outside the d1 limits " + formats::format_fixed(d1.min, 3) +
                 ".." + formats::format_fixed(d1.max, 3) + " mm");
  if (!(pen.travel_z_mm > pen.draw_z_mm))
    return bad("travel z " + formats::format_fixed(pen.travel_z_mm, 3) + " mm must be above draw z " + formats::format_fixed(pen.draw_z_mm, 3) + " mm");
  if (!(pen.clearance_mm > 0) || pen.clearance_z_mm() > pen.travel_z_mm)
    return bad("clearance " + formats::format_fixed(pen.clearance_mm, 3) + " mm must be above 0 and at most travel z - draw z = " +
               formats::format_fixed(pen.travel_z_mm - pen.draw_z_mm, 3) + " mm");
  return std::nullopt;
}

std::optional<PlanFailure> check_rings(const std::vector<std::vector<PointMm>>& rings, const std::vector<bool>& open) {
  if (rings.empty()) return failure(PlanFailure::Kind::bad_input, "there is no outline to draw");
  for (std::size_t r = 0; r < rings.size(); ++r) {
    const std::size_t least = open[r] ? 2 : 3;
    if (rings[r].size() < least)
      return failure(PlanFailure::Kind::bad_input,
                     std::string(open[r] ? "open path" : "ring") + " has " + std::to_string(rings[r].size()) +
                         " points, needs >= " + std::to_string(least),
                     static_cast<int>(r));
    for (std::size_t i = 0; i < rings[r].size(); ++i)
      if (!std::isfinite(rings[r][i].x_mm) || !std::isfinite(rings[r][i].y_mm))
        return failure(PlanFailure::Kind::bad_input, "coordinate is not a finite number", static_cast<int>(r),
                       static_cast<int>(i));
  }
  return std::nullopt;
}

Expected<std::vector<geometry::ShapeMm>, PlanFailure> compensate(const std::vector<geometry::ShapeMm>& shapes, double radius_mm) {
  if (radius_mm == 0) return shapes;
  const geometry::OffsetResult r = geometry::offset(shapes, radius_mm);
  if (!r.vanished.empty()) {
    const geometry::VanishedRing& v = r.vanished.front();
    return Unexpected(failure(PlanFailure::Kind::compensation,
                              "tool-radius compensation of " + formats::format_fixed(radius_mm, 3) + " mm removes shape " +
                                  std::to_string(v.shape) + (v.hole < 0 ? " outer ring" : " hole " + std::to_string(v.hole)) +
                                  ": " + v.reason));
  }
  return r.shapes;
}

std::vector<PointMm> rotated(const std::vector<PointMm>& pts, std::size_t start) {
  std::vector<PointMm> out;
  for (std::size_t i = 0; i < pts.size(); ++i) out.push_back(pts[(start + i) % pts.size()]);
  return out;
}

// Seam candidates: vertex 0 and up to kSeamCandidates - 1 more, evenly spread by index.
std::vector<std::size_t> seam_candidates(std::size_t n) {
  std::vector<std::size_t> c;
  const std::size_t count = std::min(n, kSeamCandidates);
  for (std::size_t k = 0; k < count; ++k) c.push_back(k * n / count);
  return c;
}

struct RingPlan {
  std::vector<PointMm> points;  // after compensation and placement, input order
  bool open = false;            // an open path: candidates are its two ends, left at the other one
  RingPose pose;
  std::vector<std::size_t> candidates;
  RingEnds ends;  // per candidate
};

JointVector at_z(JointVector q, double z) {
  q.d1_mm = z;
  return q;
}

// The heights of the pen-up moves.
PenUpHeights penup_heights(const PenHeightsMm& pen) {
  return {.draw_z_mm = pen.draw_z_mm,
          .clearance_z_mm = std::min(pen.clearance_z_mm() + kClearanceAimMm, pen.travel_z_mm),
          .ceiling_z_mm = pen.travel_z_mm};
}

struct Built {
  std::vector<Motion> motions;
};

// Where each travel of the order passes over rings drawn before it (geometry only: the same for
// every attempt), from the crossings the ordering saw.
std::vector<std::optional<OverDrawn>> over_drawn_parts(PenUpCosts& costs, const RingOrder& order) {
  std::vector<std::optional<OverDrawn>> out;
  std::vector<bool> drawn(order.order.size(), false);
  for (std::size_t k = 0; k + 1 < order.order.size(); ++k) {
    const std::size_t a = order.order[k], b = order.order[k + 1];
    drawn[a] = true;
    out.push_back(over_drawn_part(costs.crossings(a, order.seam[a], b, order.seam[b]), drawn));
  }
  return out;
}

// Joints at every ring's seam (d1 at travel z), or the failure naming the first unreachable one.
Expected<std::vector<JointVector>, PlanFailure> seam_joints(const robot::RobotDescription& robot, const Toolpath& toolpath) {
  std::vector<JointVector> out;
  for (const ToolpathRing& tr : toolpath.rings) {
    const PointMm& at = tr.points[0];
    auto q = robot::inverse_kinematics(robot, {at.x_mm, at.y_mm, toolpath.travel_z_mm, tr.phi_rad}, tr.elbow);
    if (!q) {
      PlanFailure f = failure(PlanFailure::Kind::unreachable, "the seam is not reachable", tr.ring,
                              static_cast<int>(tr.seam_index), at);
      f.ik = q.error();
      return Unexpected(f);
    }
    out.push_back(*q);
  }
  return out;
}

// The motions: the first plunge from travel z, per ring its draw runs, between rings a blended
// pen-up move, and the last lift (to the clearance height with low-travel, else travel z).
Expected<Built, PlanFailure> build_motions(const robot::RobotDescription& robot, const Toolpath& toolpath,
                                           const std::vector<JointVector>& seam_q,
                                           const std::vector<std::optional<OverDrawn>>& over_drawn,
                                           const PenHeightsMm& pen, const PlanOptions& options, const MotionLimits& lim,
                                           double period_s) {
  Built b;
  const double draw_z = toolpath.draw_z_mm;
  const PenUpHeights heights = penup_heights(pen);
  const double blend_tol = 0.5 * options.tol_mm;  // half of tol is left to simplification upstream
  JointVector q = at_z(seam_q.front(), draw_z);
  b.motions.push_back(joint_line_motion(SegmentKind::plunge, toolpath.rings.front().ring, seam_q.front(), q, lim));
  for (std::size_t k = 0; k < toolpath.rings.size(); ++k) {
    const ToolpathRing& tr = toolpath.rings[k];
    if (k > 0) {
      const JointVector seam_down = at_z(seam_q[k], draw_z);
      b.motions.push_back(penup_motion(toolpath.rings[k - 1].ring, tr.ring, q, seam_down, heights, over_drawn[k - 1],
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
      b.motions.push_back(std::move(*m));
    }
  }
  const double end_z = options.low_travel ? heights.clearance_z_mm : toolpath.travel_z_mm;
  b.motions.push_back(joint_line_motion(SegmentKind::lift, toolpath.rings.back().ring, q, at_z(q, end_z), lim));
  double t = period_s;  // samples 0 and 1 hold the start (the approach)
  for (std::size_t i = 0; i < b.motions.size(); ++i) {
    Motion& m = b.motions[i];
    if (i > 0 && m.is_draw() && !b.motions[i - 1].is_draw()) {
      // Every ring starts on a sample: its samples then depend on its own motions only. The
      // pen-up move before it holds its peak longer, the first plunge starts later.
      const double aligned = std::ceil(t / period_s) * period_s;
      Motion& before = b.motions[i - 1];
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
  return b;
}

// A ring drawn in less than one sample period has at most one pen-down sample (its start, as
// every ring starts on a sample): it would not appear on the paper; refused, not dropped.
std::optional<PlanFailure> undrawn_ring(const Toolpath& tp, const robot::SampledProgram& program, std::size_t ring_count) {
  std::vector<std::size_t> samples(ring_count, 0);
  for (const robot::ProgramSegment& seg : program.segments)
    if (seg.kind == SegmentKind::draw) samples[static_cast<std::size_t>(seg.ring)] += seg.sample_count;
  for (const ToolpathRing& r : tp.rings)
    if (samples[static_cast<std::size_t>(r.ring)] < 2)
      return failure(PlanFailure::Kind::bad_input,
                     "the ring is drawn in less than one sample period; it would not appear in the program", r.ring,
                     static_cast<int>(r.seam_index), r.points[0]);
  return std::nullopt;
}

// A check_program violation as a failure naming the ring and point (drawing) or the pen-up move.
PlanFailure validation_failure(const robot::ProgramViolation& violation, const SampleTrace& trace, std::string message) {
  // The violation names the pen-up move of a clearance failure.
  PlanFailure f = violation.kind == robot::ProgramViolation::Kind::below_clearance
                      ? failure(PlanFailure::Kind::validation, "", -1, -1, trace.intended)
                      : failure(PlanFailure::Kind::validation, std::move(message), trace.ring, trace.vertex, trace.intended);
  f.violation = violation;
  return f;
}

std::string describe_limits_fraction(const std::array<double, robot::kJointCount>& f) {
  std::string s;
  for (std::size_t j = 0; j < robot::kJointCount; ++j) {
    if (j) s.push_back(' ');
    s.append(robot::kJointNames[j]);
    s.push_back('=');
    s.append(formats::format_fixed(f[j], 3));
  }
  return s;
}

}  // namespace

std::string PlanFailure::describe() const {
  std::ostringstream out;
  if (ring >= 0) {
    out << "ring " << ring;
    if (point >= 0) out << ", point " << point;
    out << " (" << formats::format_fixed(x_mm, 3) << ", " << formats::format_fixed(y_mm, 3) << ") mm: ";
  } else if (violation) {
    out << "travel at (" << formats::format_fixed(x_mm, 3) << ", " << formats::format_fixed(y_mm, 3) << ") mm: ";
  }
  if (ik) out << ik->describe() << (message.empty() ? "" : "; ");
  if (violation) out << violation->describe() << (message.empty() ? "" : "; ");
  out << message;
  return out.str();
}

Expected<PlanResult, PlanFailure> plan_program(const robot::RobotDescription& robot,
                                               const std::vector<geometry::ShapeMm>& shapes, const PlanOptions& options) {
  return plan_program(robot, shapes, {}, options);
}

Expected<PlanResult, PlanFailure> plan_program(const robot::RobotDescription& robot,
                                               const std::vector<geometry::ShapeMm>& shapes,
                                               const std::vector<OpenPathMm>& open_paths, const PlanOptions& options) {
  const PenHeightsMm pen = resolve_pen_heights(options, robot);
  if (auto f = check_options(options, robot, pen)) return Unexpected(*f);
  std::vector<std::vector<PointMm>> input_rings = flatten(shapes);
  std::vector<bool> open(input_rings.size(), false);
  input_rings.insert(input_rings.end(), open_paths.begin(), open_paths.end());
  open.resize(input_rings.size(), true);
  if (auto f = check_rings(input_rings, open)) return Unexpected(*f);
  if (!open_paths.empty() && options.tool_radius_mm != 0)
    return Unexpected(failure(PlanFailure::Kind::compensation, "tool-radius compensation needs closed outlines; the drawing has " +
                                                                   std::to_string(open_paths.size()) + " open paths"));
  auto compensated = compensate(shapes, options.tool_radius_mm);
  if (!compensated) return Unexpected(compensated.error());
  const Placement placement{.scale = options.scale, .dx_mm = options.place_dx_mm, .dy_mm = options.place_dy_mm,
                            .rot_rad = options.place_rot_rad};
  std::vector<std::vector<PointMm>> ring_points;
  if (open_paths.empty()) {
    ring_points = flatten(place_shapes(*compensated, placement));
  } else {  // open paths have no area: turn about the mean of all points
    ring_points = flatten(*compensated);
    ring_points.insert(ring_points.end(), open_paths.begin(), open_paths.end());
    PointMm centre;
    double count = 0;
    for (const auto& r : ring_points)
      for (const PointMm& p : r) centre.x_mm += p.x_mm, centre.y_mm += p.y_mm, ++count;
    centre = {centre.x_mm / count, centre.y_mm / count};
    for (auto& r : ring_points)
      for (PointMm& p : r) p = place_point(placement, centre, p);
  }
  if (auto f = check_rings(ring_points, open)) return Unexpected(*f);

  // Orientation and elbow per ring, then seam candidates with their joints at travel height
  // (an open path's candidates are its two ends, and it is left at the other one).
  std::vector<RingPlan> rings(ring_points.size());
  for (std::size_t r = 0; r < rings.size(); ++r) {
    rings[r].points = ring_points[r];
    rings[r].open = open[r];
    auto pose = choose_ring_pose(robot, ring_points[r], static_cast<int>(r), options);
    if (!pose) return Unexpected(pose.error());
    rings[r].pose = *pose;
    const std::size_t n = ring_points[r].size();
    rings[r].candidates = open[r] ? std::vector<std::size_t>{0, n - 1} : seam_candidates(n);
    // IK at travel z (as the seam joints below), then d1 at draw z.
    auto draw_q = [&](std::size_t c) -> std::optional<JointVector> {
      auto q = robot::inverse_kinematics(
          robot, {ring_points[r][c].x_mm, ring_points[r][c].y_mm, pen.travel_z_mm, pose->phi_rad}, pose->elbow);
      return q ? std::optional<JointVector>(at_z(*q, pen.draw_z_mm)) : std::nullopt;
    };
    for (std::size_t c : rings[r].candidates) {
      rings[r].ends.entry.push_back(draw_q(c));
      rings[r].ends.exit.push_back(open[r] ? draw_q(n - 1 - c) : rings[r].ends.entry.back());
    }
  }

  // Ordering by the pen-up moves' time as planned at the first attempt's limits (the first
  // plunge and the last lift are the same for every order).
  const MotionLimits first_limits = scaled_limits(robot, kFirstLimitScale);
  std::vector<RingEnds> ends;
  std::vector<DrawnLines> lines;
  for (const RingPlan& r : rings) {
    ends.push_back(r.ends);
    lines.push_back(drawn_lines(r.points, r.open));
  }
  PenUpCosts costs(robot, std::move(ends), std::move(lines), penup_heights(pen), !options.low_travel, first_limits,
                   kOverDrawnMarginMm + options.tool_radius_mm);
  OrderingProblem problem;
  for (const RingPlan& r : rings) problem.candidate_count.push_back(r.candidates.size());
  problem.cost = [&](std::size_t a, std::size_t i, std::size_t b, std::size_t j) { return costs.clear(a, i, b, j); };
  problem.cost_after = [&](std::size_t a, std::size_t i, std::size_t b, std::size_t j, const std::vector<bool>& drawn) {
    return costs.after(a, i, b, j, drawn);
  };
  const RingOrder input = input_ring_order(problem);
  const RingOrder order = options.optimize_order ? optimize_ring_order(problem) : input;

  PlanResult result;
  Toolpath& tp = result.toolpath;
  tp.draw_z_mm = pen.draw_z_mm;
  tp.travel_z_mm = pen.travel_z_mm;
  for (std::size_t k = 0; k < order.order.size(); ++k) {
    const std::size_t r = order.order[k];
    ToolpathRing ring;
    ring.ring = static_cast<int>(r);
    ring.order = static_cast<int>(k);
    ring.seam_index = rings[r].candidates[order.seam[r]];
    ring.open = rings[r].open;
    ring.reversed = ring.open && ring.seam_index != 0;
    ring.points = ring.open ? rings[r].points : rotated(rings[r].points, ring.seam_index);
    if (ring.reversed) std::reverse(ring.points.begin(), ring.points.end());
    ring.phi_rad = rings[r].pose.phi_rad;
    ring.elbow = rings[r].pose.elbow;
    tp.rings.push_back(std::move(ring));
  }
  // The first plunge and the last lift, the same for every order.
  const double end_z = options.low_travel ? penup_heights(pen).clearance_z_mm : pen.travel_z_mm;
  const double ends_s =
      joint_line_motion(SegmentKind::plunge, -1, {pen.travel_z_mm, 0, 0, 0}, {pen.draw_z_mm, 0, 0, 0}, first_limits).duration_s +
      joint_line_motion(SegmentKind::lift, -1, {pen.draw_z_mm, 0, 0, 0}, {end_z, 0, 0, 0}, first_limits).duration_s;
  auto seam_q = seam_joints(robot, tp);
  if (!seam_q) return Unexpected(seam_q.error());
  const std::vector<std::optional<OverDrawn>> over_drawn = over_drawn_parts(costs, order);
  // Drawing at the feed is a lower bound of the duration: refuse a program too long to sample.
  double drawn_mm = 0;
  for (std::size_t r = 0; r < ring_points.size(); ++r) {
    const auto& ring = ring_points[r];
    for (std::size_t i = 0; i + (open[r] ? 1 : 0) < ring.size(); ++i)
      drawn_mm += std::hypot(ring[(i + 1) % ring.size()].x_mm - ring[i].x_mm, ring[(i + 1) % ring.size()].y_mm - ring[i].y_mm);
  }
  const double least_samples = drawn_mm / options.feed_mm_s / options.period_s;
  if (!(least_samples <= kMaxSamples))
    return Unexpected(failure(PlanFailure::Kind::bad_option,
                              "drawing " + formats::format_fixed(drawn_mm, 1) + " mm at feed " + formats::format_fixed(options.feed_mm_s, 3) +
                                  " mm/s needs over " + formats::format_int(static_cast<std::int64_t>(std::min(least_samples, 9e18))) +
                                  " samples; the limit is " + formats::format_int(kMaxSamples) + " (raise --feed or --period-ms)"));

  // Time-optimal motions, sampled, quantized and checked; re-planned with less of the limits
  // while a finite difference of the sampled program exceeds one.
  const RingPolylines polylines{ring_points, open};
  double limit_scale = kFirstLimitScale;
  std::optional<SampledMotions> sampled;
  std::vector<Motion> motions;
  const robot::PenClearance clearance{
      .d1_mm = pen.clearance_z_mm(),
      .stretch_mm = std::round((options.feed_mm_s * options.period_s + kClearanceStretchMm) * 1e6) / 1e6};
  for (int attempt = 0; attempt <= kLimitRetries; ++attempt, limit_scale *= 0.98) {
    auto built = build_motions(robot, tp, *seam_q, over_drawn, pen, options, scaled_limits(robot, limit_scale), options.period_s);
    if (!built) return Unexpected(built.error());
    auto s = sample_motions(robot, built->motions, options.period_s);
    if (!s) return Unexpected(s.error());
    s->program.clearance = clearance;
    if (auto f = undrawn_ring(tp, s->program, rings.size())) return Unexpected(*f);
    const auto violation = robot::check_program(robot, s->program);
    if (!violation) {
      sampled = std::move(*s);
      motions = std::move(built->motions);
      break;
    }
    const bool dynamic = violation->kind == robot::ProgramViolation::Kind::velocity ||
                         violation->kind == robot::ProgramViolation::Kind::acceleration;
    if (!dynamic || attempt == kLimitRetries)
      return Unexpected(validation_failure(*violation, s->trace[violation->sample], "the sampled program breaks a limit"));
  }
  // The pen-up moves as planned, for the toolpath and the report.
  for (const Motion& m : motions) {
    if (!m.penup) continue;
    const std::size_t k = tp.travels.size();
    const ToolpathRing& left = tp.rings[k];
    tp.travels.push_back({.from_order = static_cast<int>(k), .to_order = static_cast<int>(k + 1),
                          .from = left.open ? left.points.back() : left.points[0],
                          .to = tp.rings[k + 1].points[0], .time_s = m.duration_s, .peak_z_mm = m.penup->peak_z_mm,
                          .over_drawn = over_drawn[k].has_value()});
  }
  // Quantization-aware ticks (--phi-tol): pen-down goals may take the other neighbouring tick;
  // the program is checked again as it will be written.
  if (options.phi_tolerance_rad > 0) {
    choose_draw_ticks(robot, sampled->program, options.phi_tolerance_rad);
    if (const auto violation = robot::check_program(robot, sampled->program))
      return Unexpected(validation_failure(*violation, sampled->trace[violation->sample],
                                           "the quantization-aware ticks break a limit"));
  }
  if (auto f = check_path_error(robot, *sampled, polylines, options.tol_mm)) return Unexpected(*f);

  const ProgramFigures fig = measure_program(robot, *sampled, polylines);
  result.program = std::move(sampled->program);
  result.summary = fig.summary;
  PlanReport& rep = result.report;
  // Pen-up time as planned at the first attempt's limits: the first plunge, the moves, the last lift.
  rep.penup_time_input_order_s = ends_s + input.cost;
  rep.penup_time_order_estimate_s = ends_s + order.cost;
  rep.penup_time_s = fig.summary.penup_time_s;
  rep.lifts_input_order = static_cast<int>(tp.rings.size());
  rep.lifts = fig.summary.lifts;
  rep.quantization_error_max_mm = fig.summary.quantization_error_max_mm;
  rep.quantization_error_rms_mm = fig.summary.quantization_error_rms_mm;
  rep.quantization_error_max_nearest_mm = fig.nearest_max_mm;
  rep.quantization_error_rms_nearest_mm = fig.nearest_rms_mm;
  rep.path_error_max_mm = fig.path_error_max_mm;
  rep.path_error_rms_mm = fig.path_error_rms_mm;
  rep.limit_scale = limit_scale;
  const formats::ProgramSummary& s = fig.summary;
  std::ostringstream t;
  t << "duration_s " << formats::format_fixed(s.duration_s, 3) << "\n"
    << "samples " << result.program.samples.size() << " at " << formats::format_fixed(options.period_s * 1000, 3) << " ms\n"
    << "rings " << tp.rings.size() << "\n"
    << "drawn_length_mm " << formats::format_fixed(s.drawn_length_mm, 3) << "\n"
    << "penup_length_mm " << formats::format_fixed(s.penup_length_mm, 3) << "\n"
    << "penup_time_s " << formats::format_fixed(s.penup_time_s, 3) << " (ordering's estimate, the moves as planned before sampling: input order "
    << formats::format_fixed(rep.penup_time_input_order_s, 3) << ", after ordering " << formats::format_fixed(rep.penup_time_order_estimate_s, 3) << ")\n"
    << "lifts " << s.lifts << " (input order " << rep.lifts_input_order << ")\n"
    << "peak_velocity_fraction " << describe_limits_fraction(s.peak_velocity_fraction) << "\n"
    << "peak_acceleration_fraction " << describe_limits_fraction(s.peak_acceleration_fraction) << "\n"
    << "limit_scale " << formats::format_fixed(limit_scale, 4) << "\n"
    << "quantization_error_mm max " << formats::format_fixed(s.quantization_error_max_mm, 4) << " rms "
    << formats::format_fixed(s.quantization_error_rms_mm, 4) << " (ticks as written; phi-tol "
    << formats::format_fixed(options.phi_tolerance_rad * kRadToDeg, 3) << " deg"
    << (options.phi_tolerance_rad > 0 ? ", quantization-aware ticks" : ", nearest ticks") << ")\n"
    << "quantization_error_nearest_mm max " << formats::format_fixed(fig.nearest_max_mm, 4) << " rms "
    << formats::format_fixed(fig.nearest_rms_mm, 4) << " (without: every goal the nearest tick)\n"
    << "path_error_mm max " << formats::format_fixed(fig.path_error_max_mm, 4) << " rms " << formats::format_fixed(fig.path_error_rms_mm, 4) << "\n"
    << "reach_margin_mm " << formats::format_fixed(s.reach_margin_mm, 3) << "\n";
  for (const ToolpathTravel& tr : tp.travels)
    t << "penup order " << tr.from_order << " to " << tr.to_order << " time_s " << formats::format_fixed(tr.time_s, 3) << " peak_z_mm "
      << formats::format_fixed(tr.peak_z_mm, 3) << (tr.over_drawn ? " over drawn rings" : " clear") << "\n";
  for (const ToolpathRing& r : tp.rings)
    t << "ring " << r.ring << " order " << r.order << " seam " << r.seam_index << " phi_deg " << formats::format_fixed(r.phi_rad * kRadToDeg, 3)
      << " elbow " << (r.elbow == robot::Elbow::positive ? "pos" : "neg") << " margin_mm "
      << formats::format_fixed(rings[static_cast<std::size_t>(r.ring)].pose.worst_margin_mm, 3) << "\n";
  rep.text = t.str();
  return result;
}

}  // namespace scara::compiler
