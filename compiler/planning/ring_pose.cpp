#include "compiler/planning/ring_pose.hpp"

#include "compiler/planning/failure.hpp"
#include "base/number_text.hpp"
#include "robot/units.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace scara::compiler {
namespace {

using geometry::PointMm;
using robot::Elbow;
constexpr double kPi = std::numbers::pi;
// A ring is scored at about this many points (at least 1 mm apart) and vertices.
constexpr double kScorePoints = 600;
// --phi auto: a scan in steps of kCoarseStepDeg, then kRefineSteps steps either side of the
// best at each finer step.
constexpr int kCoarseStepDeg = 5;
constexpr int kCoarseSteps = 360 / kCoarseStepDeg;
constexpr double kFineStepsRad[] = {0.5 * robot::kRadPerDeg, 0.05 * robot::kRadPerDeg};
constexpr int kRefineSteps = 10;

// Points along the ring for scoring, each with the vertex that starts its edge.
struct RingSample {
  PointMm p;
  int vertex;
};

std::vector<RingSample> ring_samples(const std::vector<PointMm>& pts) {
  const std::size_t n = pts.size();
  double perimeter = 0;
  for (std::size_t i = 0; i < n; ++i)
    perimeter += std::hypot(pts[(i + 1) % n].x_mm - pts[i].x_mm, pts[(i + 1) % n].y_mm - pts[i].y_mm);
  const double step = std::max(1.0, perimeter / kScorePoints);
  const std::size_t vertex_stride = std::max<std::size_t>(1, n / static_cast<std::size_t>(kScorePoints));
  std::vector<RingSample> out;
  for (std::size_t i = 0; i < n; ++i) {
    const PointMm a = pts[i], b = pts[(i + 1) % n];
    if (i % vertex_stride == 0) out.push_back({a, static_cast<int>(i)});
    const double len = std::hypot(b.x_mm - a.x_mm, b.y_mm - a.y_mm);
    const int steps = static_cast<int>(len / step);
    for (int k = 1; k < steps; ++k) {
      const double f = static_cast<double>(k) / steps;
      out.push_back({{a.x_mm + f * (b.x_mm - a.x_mm), a.y_mm + f * (b.y_mm - a.y_mm)}, static_cast<int>(i)});
    }
  }
  return out;
}

struct Scored {
  double margin = -std::numeric_limits<double>::infinity();
  std::size_t worst = 0;  // index into the samples
};

// Margin score (mm) of one tool point, negative when it cannot be reached; `offset`: phi's.
double margin_mm(const robot::RobotDescription& robot, PointMm p, double phi, Elbow elbow, const robot::WristOffset& offset) {
  const robot::ToolPose pose{.x_mm = p.x_mm, .y_mm = p.y_mm, .z_mm = 0, .phi_rad = phi};
  const robot::ReachMargin m = robot::reach_margin(robot, pose, elbow, offset);
  double margin = m.radial_mm();
  if (margin < 0) return margin;
  const robot::Links& l = robot.links;
  const double levers[] = {0, l.l2_mm + l.l3_mm + l.l4_mm, l.l3_mm + l.l4_mm, l.l4_mm};
  for (std::size_t j = 1; j < robot::kJointCount; ++j) margin = std::min(margin, m.joint[j] * levers[j]);
  return margin;
}

// Stops once the margin is at most `to_beat` (that pose cannot win); `first`: a sample tried
// before the others (the worst of the best pose so far, most often the worst here too).
Scored score(const robot::RobotDescription& robot, const std::vector<RingSample>& samples, double phi, Elbow elbow,
             double to_beat, std::size_t first) {
  Scored s;
  const robot::WristOffset offset = robot::wrist_offset(robot.links, phi);
  if (first < samples.size() && margin_mm(robot, samples[first].p, phi, elbow, offset) <= to_beat) return s;
  s.margin = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const double m = margin_mm(robot, samples[i].p, phi, elbow, offset);
    if (m < s.margin) s.margin = m, s.worst = i;
    if (s.margin <= to_beat) break;
  }
  return s;
}

double wrap_pi(double a) {
  a = std::fmod(a + kPi, 2 * kPi);
  if (a < 0) a += 2 * kPi;
  return a - kPi;
}

}  // namespace

Expected<RingPose, PlanFailure> choose_ring_pose(const robot::RobotDescription& robot, const std::vector<PointMm>& pts,
                                                 int ring, const PlanOptions& options) {
  if (ring >= 0 && static_cast<std::size_t>(ring) < options.ring_poses.size() && options.ring_poses[static_cast<std::size_t>(ring)]) {
    const FixedRingPose& fixed = *options.ring_poses[static_cast<std::size_t>(ring)];
    PlanOptions one;
    one.phi_mode = PhiMode::constant;
    one.phi_rad = fixed.phi_rad;
    one.elbow = fixed.elbow == Elbow::positive ? ElbowChoice::positive : ElbowChoice::negative;
    return choose_ring_pose(robot, pts, ring, one);
  }
  const std::vector<RingSample> samples = ring_samples(pts);
  std::vector<Elbow> elbows;
  if (options.elbow != ElbowChoice::negative) elbows.push_back(Elbow::positive);
  if (options.elbow != ElbowChoice::positive) elbows.push_back(Elbow::negative);

  RingPose best;
  Scored best_score;
  auto consider = [&](double phi, Elbow e) {
    const Scored s = score(robot, samples, phi, e, best_score.margin, best_score.worst);
    if (s.margin > best_score.margin) best_score = s, best = {wrap_pi(phi), e, s.margin};
  };
  if (options.phi_mode == PhiMode::constant) {
    for (Elbow e : elbows) consider(options.phi_rad, e);
    if (best_score.margin >= 0) return best;
    // Name the worst point with the reason the IK gives there.
    const RingSample& w = samples[best_score.worst];
    PlanFailure f = plan_failure(PlanFailure::Kind::unreachable, "", ring, w.vertex, w.p);
    auto ik = robot::inverse_kinematics(robot, {w.p.x_mm, w.p.y_mm, 0, best.phi_rad}, best.elbow);
    if (!ik) f.ik = ik.error();
    f.message = "not reachable with phi " + scara::format_fixed(robot::rad_to_deg(options.phi_rad), 6) + " deg on the " +
                (best.elbow == Elbow::positive ? "positive" : "negative") + " elbow branch" +
                (ik ? " (joint margin too small)" : "");
    return Unexpected(f);
  }
  // Coarse scan, then two refinements around the best.
  for (Elbow e : elbows)
    for (int k = 0; k < kCoarseSteps; ++k) consider(-kPi + k * kCoarseStepDeg * robot::kRadPerDeg, e);
  for (double step : kFineStepsRad) {
    const RingPose centre = best;
    for (int k = -kRefineSteps; k <= kRefineSteps; ++k) consider(centre.phi_rad + k * step, centre.elbow);
  }
  if (best_score.margin >= 0) return best;
  const RingSample& w = samples[best_score.worst];
  PlanFailure f = plan_failure(PlanFailure::Kind::unreachable_anywhere, "", ring, w.vertex, w.p);
  f.message = "no tool orientation phi and elbow branch reaches all of it; the best leaves this point " +
              scara::format_fixed(-best_score.margin, 3) + " mm beyond reach or joint limits";
  return Unexpected(f);
}

Expected<robot::JointVector, robot::IkFailure> ik_near(const robot::RobotDescription& robot, const robot::ToolPose& pose,
                                                       Elbow elbow, const robot::JointVector& near) {
  return ik_near(robot, pose, elbow, near, robot::wrist_offset(robot.links, pose.phi_rad));
}

Expected<robot::JointVector, robot::IkFailure> ik_near(const robot::RobotDescription& robot, const robot::ToolPose& pose,
                                                       Elbow elbow, const robot::JointVector& near,
                                                       const robot::WristOffset& offset) {
  auto q = robot::inverse_kinematics_unlimited(robot.links, pose, elbow, offset);
  if (!q) return q;
  auto a = q->as_array();
  const auto ref = near.as_array();
  for (std::size_t j = 1; j < robot::kJointCount; ++j) a[j] += 2 * kPi * std::round((ref[j] - a[j]) / (2 * kPi));
  const robot::JointVector out = robot::JointVector::from_array(a);
  if (auto failure = robot::check_joint_limits(robot, out)) return Unexpected(*failure);
  return out;
}

}  // namespace scara::compiler
