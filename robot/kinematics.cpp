#include "robot/kinematics.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "robot/units.hpp"

namespace scara::robot {
namespace {

constexpr double kPi = std::numbers::pi;

// Angle in [-pi, pi).
double wrap_pi(double a) {
  a = std::fmod(a + kPi, 2 * kPi);
  if (a < 0) a += 2 * kPi;
  return a - kPi;
}

// The whole-turn shift of a that lies within [min, max], or nothing.
std::optional<double> shift_into(double a, double min, double max) {
  const double k = std::ceil((min - a) / (2 * kPi));
  const double shifted = a + k * 2 * kPi;
  if (shifted <= max) return shifted;
  return std::nullopt;
}

}  // namespace

ToolPose forward_kinematics(const Links& l, const JointVector& q) {
  const double a2 = q.theta2_rad;
  const double a23 = a2 + q.theta3_rad;
  const double a234 = a23 + q.theta4_rad;
  return {.x_mm = l.l1_mm + l.l2_mm * std::cos(a2) + l.l3_mm * std::cos(a23) + l.l4_mm * std::cos(a234),
          .y_mm = l.l2_mm * std::sin(a2) + l.l3_mm * std::sin(a23) + l.l4_mm * std::sin(a234),
          .z_mm = q.d1_mm,
          .phi_rad = a234};
}

Eigen::Matrix4d dh_link_transform(double alpha_prev_rad, double a_prev_mm, double theta_rad, double d_mm) {
  const double ct = std::cos(theta_rad), st = std::sin(theta_rad);
  const double ca = std::cos(alpha_prev_rad), sa = std::sin(alpha_prev_rad);
  Eigen::Matrix4d t;
  t << ct, -st, 0, a_prev_mm,
       st * ca, ct * ca, -sa, -sa * d_mm,
       st * sa, ct * sa, ca, ca * d_mm,
       0, 0, 0, 1;
  return t;
}

Eigen::Matrix4d forward_kinematics_dh(const Links& l, const JointVector& q) {
  // Table 1: alpha all 0; a = 0, l1, l2, l3; d = d1, 0, 0, 0; theta = 0, theta2, theta3, theta4.
  const Eigen::Matrix4d t01 = dh_link_transform(0, 0, 0, q.d1_mm);
  const Eigen::Matrix4d t12 = dh_link_transform(0, l.l1_mm, q.theta2_rad, 0);
  const Eigen::Matrix4d t23 = dh_link_transform(0, l.l2_mm, q.theta3_rad, 0);
  const Eigen::Matrix4d t34 = dh_link_transform(0, l.l3_mm, q.theta4_rad, 0);
  const Eigen::Matrix4d t4_tool = dh_link_transform(0, l.l4_mm, 0, 0);  // the fixed "5th axis"
  return t01 * t12 * t23 * t34 * t4_tool;
}

std::string IkFailure::describe() const {
  std::ostringstream out;
  out.precision(6);
  switch (kind) {
    case Kind::not_finite:
      out << "the pose has a coordinate that is not a finite number";
      break;
    case Kind::beyond_outer_reach:
      out << "beyond the outer reach: the wrist is " << wrist_radius_mm << " mm from axis 2, more than l2 + l3 = "
          << reach_bound_mm << " mm";
      break;
    case Kind::inside_inner_reach:
      out << "inside the inner reach: the wrist is " << wrist_radius_mm << " mm from axis 2, less than |l2 - l3| = "
          << reach_bound_mm << " mm";
      break;
    case Kind::joint_limit: {
      const std::string_view unit = joint_display_unit(joint);
      out << joint_name(joint) << " = " << joint_display_value(joint, value) << ' ' << unit << " is "
          << (value > limit ? "above its maximum " : "below its minimum ") << joint_display_value(joint, limit) << ' '
          << unit;
      break;
    }
  }
  return out.str();
}

namespace {

bool finite_pose(const ToolPose& pose) {
  return std::isfinite(pose.x_mm) && std::isfinite(pose.y_mm) && std::isfinite(pose.z_mm) && std::isfinite(pose.phi_rad);
}

// Eq. 8-9: wrist point B, origin moved to axis 2, and its distance from axis 2.
struct Wrist {
  double x_mm, y_mm, r_mm;
};
Wrist wrist_point(const Links& l, const ToolPose& pose, const WristOffset& offset) {
  const double xb = pose.x_mm - l.l1_mm - offset.x_mm;
  const double yb = pose.y_mm - offset.y_mm;
  return {xb, yb, std::hypot(xb, yb)};
}

Expected<JointVector, IkFailure> ik_from_wrist(const Links& l, const ToolPose& pose, Elbow elbow, const Wrist& w) {
  const double xb = w.x_mm, yb = w.y_mm, r = w.r_mm;
  const double outer = l.l2_mm + l.l3_mm;
  const double inner = std::abs(l.l2_mm - l.l3_mm);
  if (r > outer) return Unexpected(IkFailure{.kind = IkFailure::Kind::beyond_outer_reach, .wrist_radius_mm = r, .reach_bound_mm = outer});
  if (r < inner || r == 0)
    return Unexpected(IkFailure{.kind = IkFailure::Kind::inside_inner_reach, .wrist_radius_mm = r, .reach_bound_mm = inner});
  // Eq. 10-13 by the law of cosines; the sine from the factored form (Heron), exact at the bounds.
  const double cos3 = (r * r - l.l2_mm * l.l2_mm - l.l3_mm * l.l3_mm) / (2 * l.l2_mm * l.l3_mm);
  const double sin3_sq = (r - inner) * (r + inner) * (outer - r) * (outer + r);
  const double sin3 = std::sqrt(std::max(0.0, sin3_sq)) / (2 * l.l2_mm * l.l3_mm);
  const double sign = elbow == Elbow::positive ? 1.0 : -1.0;
  const double theta3 = std::atan2(sign * sin3, cos3);
  // Eq. 14-15: alpha is the angle at axis 2 between OB and link 2.
  const double alpha = std::atan2(l.l3_mm * sin3, l.l2_mm + l.l3_mm * cos3);
  const double theta2 = std::atan2(yb, xb) - sign * alpha;
  // Eq. 16.
  const double theta4 = pose.phi_rad - theta2 - theta3;
  return JointVector{.d1_mm = pose.z_mm, .theta2_rad = wrap_pi(theta2), .theta3_rad = theta3, .theta4_rad = wrap_pi(theta4)};
}

}  // namespace

WristOffset wrist_offset(const Links& l, double phi_rad) {
  return {.x_mm = l.l4_mm * std::cos(phi_rad), .y_mm = l.l4_mm * std::sin(phi_rad)};
}

Expected<JointVector, IkFailure> inverse_kinematics_unlimited(const Links& l, const ToolPose& pose, Elbow elbow) {
  if (!finite_pose(pose)) return Unexpected(IkFailure{});
  return ik_from_wrist(l, pose, elbow, wrist_point(l, pose, wrist_offset(l, pose.phi_rad)));
}

Expected<JointVector, IkFailure> inverse_kinematics_unlimited(const Links& l, const ToolPose& pose, Elbow elbow,
                                                              const WristOffset& offset) {
  if (!finite_pose(pose)) return Unexpected(IkFailure{});
  return ik_from_wrist(l, pose, elbow, wrist_point(l, pose, offset));
}

std::optional<IkFailure> check_joint_limits(const RobotDescription& robot, const JointVector& q) {
  for (std::size_t i = 0; i < kJointCount; ++i) {
    const JointId j = static_cast<JointId>(i);
    const JointLimits& lim = robot.joint(j).limits;
    const double v = q[j];
    if (!(v >= lim.min))
      return IkFailure{.kind = IkFailure::Kind::joint_limit, .joint = j, .value = v, .limit = lim.min};
    if (!(v <= lim.max))
      return IkFailure{.kind = IkFailure::Kind::joint_limit, .joint = j, .value = v, .limit = lim.max};
  }
  return std::nullopt;
}

Expected<JointVector, IkFailure> inverse_kinematics(const RobotDescription& robot, const ToolPose& pose, Elbow elbow) {
  auto solution = inverse_kinematics_unlimited(robot.links, pose, elbow);
  if (!solution) return solution;
  std::array<double, kJointCount> q = solution->as_array();
  for (std::size_t i = 1; i < kJointCount; ++i) {
    const JointLimits& lim = robot.joints[i].limits;
    if (auto shifted = shift_into(q[i], lim.min, lim.max)) q[i] = *shifted;
  }
  const JointVector joints = JointVector::from_array(q);
  if (auto failure = check_joint_limits(robot, joints)) return Unexpected(*failure);
  return joints;
}

ReachMargin reach_margin(const RobotDescription& robot, const ToolPose& pose, Elbow elbow) {
  return reach_margin(robot, pose, elbow, wrist_offset(robot.links, pose.phi_rad));
}

ReachMargin reach_margin(const RobotDescription& robot, const ToolPose& pose, Elbow elbow, const WristOffset& offset) {
  const Links& l = robot.links;
  ReachMargin m;
  const Wrist w = wrist_point(l, pose, offset);
  m.outer_mm = l.l2_mm + l.l3_mm - w.r_mm;
  m.inner_mm = w.r_mm - std::abs(l.l2_mm - l.l3_mm);
  if (!finite_pose(pose)) return m;
  auto solution = ik_from_wrist(l, pose, elbow, w);
  if (!solution) return m;
  std::array<double, kJointCount> q = solution->as_array();
  for (std::size_t i = 0; i < kJointCount; ++i) {
    const JointLimits& lim = robot.joints[i].limits;
    if (i > 0)
      if (auto shifted = shift_into(q[i], lim.min, lim.max)) q[i] = *shifted;
    m.joint[i] = std::min(q[i] - lim.min, lim.max - q[i]);
  }
  return m;
}

ReachAnnulus wrist_reach_annulus(const Links& l) {
  return {std::abs(l.l2_mm - l.l3_mm), l.l2_mm + l.l3_mm};
}

ReachAnnulus tool_reach_annulus(const Links& l) {
  const ReachAnnulus wrist = wrist_reach_annulus(l);
  return {std::max(0.0, wrist.inner_mm - l.l4_mm), wrist.outer_mm + l.l4_mm};
}

}  // namespace scara::robot
