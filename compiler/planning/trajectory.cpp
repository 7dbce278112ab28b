#include "compiler/planning/trajectory.hpp"

#include <algorithm>
#include <cmath>

#include "compiler/planning/failure.hpp"
#include "compiler/planning/ring_pose.hpp"

namespace scara::compiler {

using geometry::PointMm;
using robot::JointVector;

namespace {
// Fewest grid intervals of an arc and of a line.
constexpr int kMinArcSteps = 8;
constexpr int kMinLineSteps = 2;
// The derivatives' finite-difference step: this share of 1 mm, the piece's length or its
// curvature radius, whichever is least.
constexpr double kDerivativeStepShare = 1e-3;
}  // namespace

MotionLimits scaled_limits(const robot::RobotDescription& robot, double factor) {
  MotionLimits m;
  for (std::size_t j = 0; j < robot::kJointCount; ++j) {
    m.velocity[j] = robot.joints[j].limits.velocity * factor;
    m.acceleration[j] = robot.joints[j].limits.acceleration * factor;
  }
  return m;
}

Motion joint_line_motion(robot::SegmentKind kind, int ring, const JointVector& q0, const JointVector& q1,
                         const MotionLimits& limits) {
  Motion m;
  m.kind = kind;
  m.ring = ring;
  m.q0 = q0;
  m.q1 = q1;
  JointArray dq;
  for (std::size_t j = 0; j < robot::kJointCount; ++j) dq[j] = q1.as_array()[j] - q0.as_array()[j];
  m.line = line_profile(dq, limits);
  m.duration_s = m.line.duration_s();
  return m;
}

Motion penup_motion(int ring_left, int ring_entered, const JointVector& q0, const JointVector& q1,
                    const PenUpHeights& heights, const std::optional<OverDrawn>& over_drawn, bool to_ceiling,
                    const MotionLimits& limits) {
  Motion m;
  m.kind = robot::SegmentKind::travel;
  m.ring_left = ring_left;
  m.ring_entered = ring_entered;
  m.penup = plan_penup_move(q0, q1, heights, over_drawn, to_ceiling, limits);
  m.q0 = q0;
  m.q1 = q1;
  m.duration_s = m.penup->duration_s;
  return m;
}

PointMm Motion::point_at(double t_local, std::size_t* interval, int* piece) const {
  const std::vector<double>& t = timing.t;
  t_local = std::clamp(t_local, 0.0, t.back());
  std::size_t i = static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), t_local) - t.begin());
  i = i == 0 ? 0 : std::min(i - 1, t.size() - 2);
  const double s = path_position(grid, timing, i, t_local - t[i]);
  const int k = grid_piece[i + 1];
  if (interval) *interval = i;
  if (piece) *piece = k;
  return run[static_cast<std::size_t>(k)].at(s - piece_start_s[static_cast<std::size_t>(k)]);
}

Expected<JointVector, robot::IkFailure> Motion::joints_at(const robot::RobotDescription& robot, double t_local) const {
  if (penup) return penup->joints_at(t_local);
  if (!is_draw()) {
    const double s = line.s_at(t_local);
    auto a = q0.as_array();
    const auto b = q1.as_array();
    for (std::size_t j = 0; j < robot::kJointCount; ++j) a[j] += s * (b[j] - a[j]);
    // The ends exactly, so rest samples are equal.
    if (s <= 0) return q0;
    if (s >= 1) return q1;
    return JointVector::from_array(a);
  }
  if (t_local <= 0) return grid_q.front();
  if (t_local >= duration_s) return grid_q.back();
  std::size_t i = 0;
  const PointMm p = point_at(t_local, &i);
  return ik_near(robot, {p.x_mm, p.y_mm, z_mm, phi_rad}, elbow, grid_q[i]);
}

Expected<Motion, PlanFailure> draw_run_motion(const robot::RobotDescription& robot, const PathRun& run, int ring,
                                              double phi_rad, robot::Elbow elbow, double z_mm, const JointVector& q_near,
                                              const MotionLimits& limits, double feed_mm_s, double grid_step_mm) {
  Motion m;
  m.kind = robot::SegmentKind::draw;
  m.ring = ring;
  m.run = run;
  m.phi_rad = phi_rad;
  m.elbow = elbow;
  m.z_mm = z_mm;
  JointVector q_prev = q_near;
  double s0 = 0;
  const robot::WristOffset offset = robot::wrist_offset(robot.links, phi_rad);
  auto ik_at = [&](const PathPiece& piece, double s_local, const JointVector& near) {
    const PointMm p = piece.at(s_local);
    return ik_near(robot, {p.x_mm, p.y_mm, z_mm, phi_rad}, elbow, near, offset);
  };
  for (std::size_t k = 0; k < run.size(); ++k) {
    const PathPiece& piece = run[k];
    m.piece_start_s.push_back(s0);
    const int min_steps = piece.kind == PathPiece::Kind::arc ? kMinArcSteps : kMinLineSteps;
    const int steps = std::max(min_steps, static_cast<int>(std::ceil(piece.length_mm / grid_step_mm)));
    // Derivative step: small against the piece's length and curvature radius.
    const double h =
        kDerivativeStepShare * std::min({1.0, piece.length_mm, piece.kind == PathPiece::Kind::arc ? piece.radius_mm : 1.0});
    for (int i = 0; i <= steps; ++i) {
      const double s_local = piece.length_mm * i / steps;
      auto q = ik_at(piece, s_local, q_prev);
      auto q_plus = q ? ik_at(piece, s_local + h, *q) : q;
      auto q_minus = q ? ik_at(piece, s_local - h, *q) : q;
      if (!q || !q_plus || !q_minus) {
        const auto& bad = !q ? q : !q_plus ? q_plus : q_minus;
        const PointMm p = piece.at(s_local);
        PlanFailure f = plan_failure(PlanFailure::Kind::unreachable, "", ring, piece.vertex, p);
        f.ik = bad.error();
        f.message = "not reachable along the drawn path";
        return Unexpected(f);
      }
      PathGridPoint g;
      g.s = s0 + s_local;
      const auto a = q->as_array(), ap = q_plus->as_array(), am = q_minus->as_array();
      for (std::size_t j = 0; j < robot::kJointCount; ++j) {
        g.dq[j] = (ap[j] - am[j]) / (2 * h);
        g.ddq[j] = (ap[j] - 2 * a[j] + am[j]) / (h * h);
      }
      m.grid.push_back(g);
      m.grid_piece.push_back(static_cast<int>(k));
      m.grid_q.push_back(*q);
      q_prev = *q;
    }
    s0 += piece.length_mm;
  }
  std::string why;
  auto timing = time_optimal_timing(m.grid, limits, feed_mm_s, &why);
  if (!timing) {
    const PointMm p = run.front().at(0);
    return Unexpected(plan_failure(PlanFailure::Kind::unreachable, why, ring, run.front().vertex, p));
  }
  m.timing = *timing;
  m.duration_s = m.timing.duration_s();
  return m;
}

}  // namespace scara::compiler
