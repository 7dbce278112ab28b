#pragma once
// Tool orientation phi and elbow branch of each ring, and IK that follows a path continuously.
//
// A ring is drawn with one constant phi and one elbow branch (flips only while the pen is up).
// Score of a (phi, elbow) for a ring: the worst, over points along the ring, of
//     min(radial reach margin, joint margin_j * lever_j)   (mm)
// with levers l2 + l3 + l4 (theta2), l3 + l4 (theta3), l4 (theta4): a joint margin as the tool
// displacement it allows. --phi auto maximises it over phi (5 deg scan, then 0.5 and 0.05 deg
// refinements around the best), --elbow auto over both branches.
#include <optional>
#include <vector>

#include "compiler/planning/plan.hpp"
#include "geometry/polygon.hpp"
#include "robot/description.hpp"
#include "robot/joints.hpp"
#include "robot/kinematics.hpp"

namespace scara::compiler {

struct RingPose {
  double phi_rad = 0;
  robot::Elbow elbow = robot::Elbow::positive;
  double worst_margin_mm = 0;  //!< the score above at the chosen pose
};

//! phi and elbow for the closed ring `points` (input ring number `ring`) under the options,
//! or where and why it cannot be reached.
Expected<RingPose, PlanFailure> choose_ring_pose(const robot::RobotDescription& robot,
                                                 const std::vector<geometry::PointMm>& points, int ring,
                                                 const PlanOptions& options);

//! IK on a branch with each revolute angle the whole turn nearest to `near` (continuity),
//! then the joint limits; never clamps.
Expected<robot::JointVector, robot::IkFailure> ik_near(const robot::RobotDescription& robot, const robot::ToolPose& pose,
                                                       robot::Elbow elbow, const robot::JointVector& near);
//! The same for `offset` = robot::wrist_offset(robot.links, pose.phi_rad).
Expected<robot::JointVector, robot::IkFailure> ik_near(const robot::RobotDescription& robot, const robot::ToolPose& pose,
                                                       robot::Elbow elbow, const robot::JointVector& near,
                                                       const robot::WristOffset& offset);

}  // namespace scara::compiler
