#include "compiler/planning/program_figures.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "compiler/planning/draw_path.hpp"
#include "compiler/planning/failure.hpp"
#include "robot/kinematics.hpp"
#include "robot/servo_conversion.hpp"

namespace scara::compiler {
namespace {

using geometry::PointMm;
using robot::JointVector;

JointVector tick_joints(const robot::RobotDescription& robot, const robot::ProgramSample& s) {
  std::array<double, robot::kJointCount> a{};
  for (std::size_t j = 0; j < robot::kJointCount; ++j) a[j] = robot::tick_to_joint(robot.joints[j], s.goal_tick[j]);
  return JointVector::from_array(a);
}

PointMm fk_xy(const robot::RobotDescription& robot, const JointVector& q) {
  const robot::ToolPose p = robot::forward_kinematics(robot.links, q);
  return {p.x_mm, p.y_mm};
}

double dist(PointMm a, PointMm b) { return std::hypot(a.x_mm - b.x_mm, a.y_mm - b.y_mm); }

// Distance to the ring near a vertex (edges from kLocalBefore vertices before it to kLocalAfter
// after), else (farther than `enough` there, or a ring of at most kLocalRingMinPoints) to the whole ring.
constexpr std::size_t kLocalRingMinPoints = 16;
constexpr int kLocalBefore = 3, kLocalAfter = 4;
// A path error up to this is taken from the edges near the sample's vertex, mm (an error
// figure larger than that is measured against the whole ring).
constexpr double kNearVertexMm = 1.0;

double distance_near(const std::vector<PointMm>& ring, bool open, int vertex, PointMm p, double enough) {
  const std::size_t n = ring.size();
  if (n > kLocalRingMinPoints && vertex >= 0) {
    std::array<PointMm, kLocalBefore + kLocalAfter + 1> local{};
    std::size_t count = 0;
    const int ring_count = static_cast<int>(n);
    for (int k = -kLocalBefore; k <= kLocalAfter; ++k) {
      const int i = vertex + k;
      if (open && (i < 0 || i >= ring_count)) continue;
      local[count++] = ring[static_cast<std::size_t>((i % ring_count + ring_count) % ring_count)];
    }
    // `local` is an open chain: measure its edges one by one.
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i + 1 < count; ++i)
      best = std::min(best, distance_to_ring_mm(std::array<PointMm, 2>{local[i], local[i + 1]}, p));
    if (best <= enough) return best;
  }
  return open ? distance_to_open_path_mm(ring, p) : distance_to_ring_mm(ring, p);
}

JointVector nearest_tick_joints(const robot::RobotDescription& robot, const JointVector& q) {
  std::array<double, robot::kJointCount> a{};
  for (std::size_t j = 0; j < robot::kJointCount; ++j)
    a[j] = robot::tick_to_joint(robot.joints[j], robot::joint_to_tick(robot.joints[j], q.as_array()[j]).tick);
  return JointVector::from_array(a);
}

}  // namespace

// Added to the quantization floor for rounding, mm.
constexpr double kFloorSlackMm = 1e-6;

double quantization_floor_mm(const robot::RobotDescription& robot, const JointVector& q) {
  const robot::Links& l = robot.links;
  const PointMm tool = fk_xy(robot, q);
  const PointMm axis2{l.l1_mm, 0};
  const PointMm axis3{l.l1_mm + l.l2_mm * std::cos(q.theta2_rad), l.l2_mm * std::sin(q.theta2_rad)};
  const double levers[] = {0, dist(tool, axis2), dist(tool, axis3), l.l4_mm};
  double floor = kFloorSlackMm;
  for (std::size_t j = 1; j < robot::kJointCount; ++j) floor += levers[j] * 0.5 * robot::joint_units_per_tick(robot.joints[j]);
  return floor;
}

std::optional<PlanFailure> check_path_error(const robot::RobotDescription& robot, const SampledMotions& sampled,
                                            const RingPolylines& rings, double tol_mm) {
  for (std::size_t k = 0; k < sampled.program.samples.size(); ++k) {
    const robot::ProgramSample& s = sampled.program.samples[k];
    const SampleTrace& tr = sampled.trace[k];
    if (!s.pen_down || tr.ring < 0) continue;
    const PointMm p = fk_xy(robot, tick_joints(robot, s));
    const double bound = tol_mm + quantization_floor_mm(robot, s.q);
    const double d = distance_near(rings.points[static_cast<std::size_t>(tr.ring)], rings.open[static_cast<std::size_t>(tr.ring)], tr.vertex, p, bound);
    if (d > bound) {
      PlanFailure f = plan_failure(PlanFailure::Kind::path_error, "", tr.ring, tr.vertex, p);
      f.message = "sample " + std::to_string(k) + ": the quantized ticks put the tool " + std::to_string(d) +
                  " mm from the outline, more than tol + quantization floor = " + std::to_string(bound) + " mm";
      return f;
    }
    // Between this goal and the next one of the same ring, halfway in joint space.
    if (k + 1 >= sampled.program.samples.size()) continue;
    const robot::ProgramSample& next = sampled.program.samples[k + 1];
    if (!next.pen_down || sampled.trace[k + 1].ring != tr.ring) continue;
    const auto a = tick_joints(robot, s).as_array(), b = tick_joints(robot, next).as_array();
    std::array<double, robot::kJointCount> mid{};
    for (std::size_t j = 0; j < robot::kJointCount; ++j) mid[j] = 0.5 * (a[j] + b[j]);
    const PointMm m = fk_xy(robot, JointVector::from_array(mid));
    const double mid_bound = tol_mm + std::max(quantization_floor_mm(robot, s.q), quantization_floor_mm(robot, next.q));
    const double dm = distance_near(rings.points[static_cast<std::size_t>(tr.ring)], rings.open[static_cast<std::size_t>(tr.ring)], tr.vertex, m, mid_bound);
    if (dm > mid_bound) {
      PlanFailure f = plan_failure(PlanFailure::Kind::path_error, "", tr.ring, tr.vertex, m);
      f.message = "between samples " + std::to_string(k) + " and " + std::to_string(k + 1) + " the tool passes " +
                  std::to_string(dm) + " mm from the outline, more than tol + quantization floor = " +
                  std::to_string(mid_bound) + " mm";
      return f;
    }
  }
  return std::nullopt;
}

ProgramFigures measure_program(const robot::RobotDescription& robot, const SampledMotions& sampled,
                               const RingPolylines& rings) {
  ProgramFigures fig;
  formats::ProgramSummary& sum = fig.summary;
  const auto& samples = sampled.program.samples;
  const double dt = sampled.program.period_s;
  const std::size_t n = samples.size();
  sum.duration_s = n > 0 ? static_cast<double>(n - 1) * dt : 0.0;
  for (const robot::ProgramSegment& seg : sampled.program.segments)
    if (seg.kind == robot::SegmentKind::lift) ++sum.lifts;
  for (std::size_t r = 0; r < rings.points.size(); ++r) {
    const auto& ring = rings.points[r];
    const std::size_t edges = rings.open[r] ? ring.size() - 1 : ring.size();
    for (std::size_t i = 0; i < edges; ++i) sum.drawn_length_mm += dist(ring[i], ring[(i + 1) % ring.size()]);
  }
  // Pen-up length and time: FK path of consecutive samples not both pen down.
  for (std::size_t k = 0; k + 1 < n; ++k) {
    if (samples[k].pen_down && samples[k + 1].pen_down) continue;
    const robot::ToolPose a = robot::forward_kinematics(robot.links, samples[k].q);
    const robot::ToolPose b = robot::forward_kinematics(robot.links, samples[k + 1].q);
    const double len = std::sqrt(std::pow(a.x_mm - b.x_mm, 2) + std::pow(a.y_mm - b.y_mm, 2) + std::pow(a.z_mm - b.z_mm, 2));
    sum.penup_length_mm += len;
    if (len > 0) sum.penup_time_s += dt;
  }
  for (std::size_t j = 0; j < robot::kJointCount; ++j) {
    const robot::JointLimits& lim = robot.joints[j].limits;
    for (std::size_t k = 0; k + 1 < n; ++k) {
      const double v = (samples[k + 1].q.as_array()[j] - samples[k].q.as_array()[j]) / dt;
      sum.peak_velocity_fraction[j] = std::max(sum.peak_velocity_fraction[j], std::abs(v) / lim.velocity);
      if (k + 2 < n) {
        const double a = (samples[k + 2].q.as_array()[j] - 2 * samples[k + 1].q.as_array()[j] + samples[k].q.as_array()[j]) / (dt * dt);
        sum.peak_acceleration_fraction[j] = std::max(sum.peak_acceleration_fraction[j], std::abs(a) / lim.acceleration);
      }
    }
  }
  double q_sq = 0, p_sq = 0, n_sq = 0;
  std::size_t drawn = 0;
  sum.reach_margin_mm = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < n; ++k) {
    const robot::ProgramSample& s = samples[k];
    const SampleTrace& tr = sampled.trace[k];
    if (!s.pen_down || tr.ring < 0) continue;
    ++drawn;
    const PointMm planned = fk_xy(robot, s.q);
    const PointMm quantized = fk_xy(robot, tick_joints(robot, s));
    const double eq = dist(planned, quantized);
    sum.quantization_error_max_mm = std::max(sum.quantization_error_max_mm, eq);
    q_sq += eq * eq;
    const double ep = distance_near(rings.points[static_cast<std::size_t>(tr.ring)], rings.open[static_cast<std::size_t>(tr.ring)], tr.vertex, quantized, kNearVertexMm);
    fig.path_error_max_mm = std::max(fig.path_error_max_mm, ep);
    p_sq += ep * ep;
    const double en = dist(planned, fk_xy(robot, nearest_tick_joints(robot, s.q)));
    fig.nearest_max_mm = std::max(fig.nearest_max_mm, en);
    n_sq += en * en;
    const robot::ToolPose pose = robot::forward_kinematics(robot.links, s.q);
    const robot::Elbow elbow = s.q.theta3_rad >= 0 ? robot::Elbow::positive : robot::Elbow::negative;
    sum.reach_margin_mm = std::min(sum.reach_margin_mm, robot::reach_margin(robot, pose, elbow).radial_mm());
  }
  if (drawn > 0) {
    sum.quantization_error_rms_mm = std::sqrt(q_sq / static_cast<double>(drawn));
    fig.path_error_rms_mm = std::sqrt(p_sq / static_cast<double>(drawn));
    fig.nearest_rms_mm = std::sqrt(n_sq / static_cast<double>(drawn));
  } else {
    sum.reach_margin_mm = 0;
  }
  return fig;
}

}  // namespace scara::compiler
