#pragma once
// Kinematics of the PRRR SCARA (equations and Table 1 in docs/paper.md): pure functions, no I/O.
//
// Base frame: origin on axis 1, x towards axis 2 at joint zero, z up along d1.
// Forward: eq. 6 (closed form) and eq. 4 with Table 1 (DH product, Craig's modified convention).
// Inverse: the geometric method of eq. 8-16. theta3 and alpha are evaluated with atan2 of the
// law-of-cosines sine and cosine instead of acos: the same angles, but accurate near full
// extension where acos loses half the digits.
#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>

#include "robot/description.hpp"
#include "base/expected.hpp"
#include "robot/joints.hpp"

namespace scara::robot {

//! Tool pose from eq. 6. phi = theta2 + theta3 + theta4 (not wrapped).
ToolPose forward_kinematics(const Links& links, const JointVector& q);

//! One link transform of eq. 4: T_(i-1)_i from alpha_(i-1), a_(i-1), theta_i, d_i.
Eigen::Matrix4d dh_link_transform(double alpha_prev_rad, double a_prev_mm, double theta_rad, double d_mm);

//! T_base_tool as the product of Table 1's link transforms and the fixed tool frame (l4 along x).
Eigen::Matrix4d forward_kinematics_dh(const Links& links, const JointVector& q);

//! Why a pose has no joint solution.
struct IkFailure {
  enum class Kind {
    not_finite,          //!< a coordinate is NaN or infinite
    beyond_outer_reach,  //!< wrist farther from axis 2 than l2 + l3
    inside_inner_reach,  //!< wrist nearer to axis 2 than |l2 - l3|
    joint_limit,         //!< a solution exists but a joint leaves its limits
  };
  Kind kind = Kind::not_finite;
  double wrist_radius_mm = 0;  //!< |OB| measured from axis 2
  double reach_bound_mm = 0;   //!< the bound it broke (reach kinds)
  JointId joint = JointId::d1; //!< joint_limit only
  double value = 0;            //!< joint_limit only: the joint value (mm or rad)
  double limit = 0;            //!< joint_limit only: the limit it broke (mm or rad)

  //! One line, with degrees for revolute joints: "theta3 = 152.1 deg is above its limit 150 deg".
  std::string describe() const;
};

//! Joint values for a tool pose on one elbow branch, without looking at joint limits.
//! Revolute angles are wrapped into [-pi, pi).
Expected<JointVector, IkFailure> inverse_kinematics_unlimited(const Links& links, const ToolPose& pose,
                                                              Elbow elbow);

//! The wrist point's offset from the tool point, l4 (cos phi, sin phi): made once for the many
//! poses of one phi, it spares the IK and reach margins below their sine and cosine.
struct WristOffset {
  double x_mm = 0;
  double y_mm = 0;
};
WristOffset wrist_offset(const Links& links, double phi_rad);

//! The same as above for `offset` = wrist_offset(links, pose.phi_rad).
Expected<JointVector, IkFailure> inverse_kinematics_unlimited(const Links& links, const ToolPose& pose, Elbow elbow,
                                                              const WristOffset& offset);

//! Joint values for a tool pose on one elbow branch within every joint limit, or why not.
//! A revolute angle is shifted by a whole turn when that brings it inside its limits. Never clamps.
Expected<JointVector, IkFailure> inverse_kinematics(const RobotDescription& robot, const ToolPose& pose,
                                                    Elbow elbow);

//! The first joint outside its limits, if any.
std::optional<IkFailure> check_joint_limits(const RobotDescription& robot, const JointVector& q);

//! How far a pose is from the edges of what the arm can do (negative: violated).
struct ReachMargin {
  double outer_mm = 0;   //!< l2 + l3 - |OB|
  double inner_mm = 0;   //!< |OB| - |l2 - l3|
  std::array<double, kJointCount> joint{};  //!< distance to the nearer limit, mm or rad
  //! min(outer_mm, inner_mm)
  double radial_mm() const { return outer_mm < inner_mm ? outer_mm : inner_mm; }
};

//! Reach margin of a pose on a branch. When the wrist is out of reach, radial_mm() is negative
//! and the joint margins are left at 0.
ReachMargin reach_margin(const RobotDescription& robot, const ToolPose& pose, Elbow elbow);
//! The same for `offset` = wrist_offset(robot.links, pose.phi_rad).
ReachMargin reach_margin(const RobotDescription& robot, const ToolPose& pose, Elbow elbow, const WristOffset& offset);

//! Radii (mm, about axis 2) the tool point can reach with a free phi, ignoring joint limits.
struct ReachAnnulus {
  double inner_mm = 0;
  double outer_mm = 0;
};
ReachAnnulus tool_reach_annulus(const Links& links);
ReachAnnulus wrist_reach_annulus(const Links& links);

}  // namespace scara::robot
