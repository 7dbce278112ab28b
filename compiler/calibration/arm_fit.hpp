#pragma once
// The camera's mapping and the arm's own geometry fitted together from one photo of marks drawn
// with both elbows: where the arm's model is wrong the two elbows' marks disagree, whatever the
// camera; a plane mapping alone cannot absorb that.
//
// Model: the undistorted pixel u of a mark, through the homography H, lies where forward
// kinematics with the fitted links and joint zeros puts the joint values the mark was drawn at:
//     H(u) = FK(l1, l2, l3, l4; theta2, theta3 + d3, theta4 + d4)
// Gauss-Newton with Levenberg-Marquardt damping and analytic Jacobians over H's 8 entries
// (h22 = 1) and l3, l4, d3, d4. A pen off the link's line (a lateral offset) is l4 and d4 together.
// What a photo cannot see, kept at the description's values: the overall scale (every length
// and H's scale together: l2 sets it), the base's place (l1: a translation) and its rotation
// (theta2's zero: a turn about axis 2); H takes them.
#include <array>
#include <string>
#include <vector>

#include "compiler/calibration/calibration.hpp"
#include "robot/description.hpp"
#include "base/expected.hpp"
#include "robot/joints.hpp"

namespace scara::compiler {

//! One mark: its pixel and the joint values it was drawn at (from the ticks, the nominal zeros).
struct ArmObservation {
  PointPx p_img_px;            //!< undistorted px
  robot::JointVector q;        //!< joint values of the description the marks were drawn with
  geometry::PointMm commanded_mm;  //!< FK of q with the nominal links (the plain fit's target)
};

//! The fitted parameters, by index.
enum ArmParameter { kL3, kL4, kZero3, kZero4, kArmParameterCount };

//! "l3_mm", "l4_mm", "theta3 zero", "theta4 zero".
const char* arm_parameter_name(int parameter);

struct ArmFit {
  Calibration calibration;               //!< H, its rms and point count (no leave-one-out)
  robot::Links links;                    //!< l1, l2 as given; l3, l4 fitted
  std::array<double, kArmParameterCount> value{};           //!< l3, l4 mm; d3, d4 rad (joint-value offsets)
  std::array<double, kArmParameterCount> standard_error{};  //!< same units, from the residuals' scatter
  std::array<double, robot::kJointCount> zero_tick{};       //!< fitted servo zero ticks (d1, theta2 as given)
  std::vector<geometry::PointMm> residual_mm;  //!< H(u) - FK, per observation
  int iterations = 0;
};

//! Fits H and the arm. Fails (saying why) with fewer than 8 observations, observations of one
//! elbow only, a singular problem or no convergence.
Expected<ArmFit, std::string> fit_arm(const robot::RobotDescription& robot, const std::vector<ArmObservation>& observations,
                                      const std::vector<robot::Elbow>& elbows);

}  // namespace scara::compiler
