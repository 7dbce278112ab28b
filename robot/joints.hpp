#pragma once
// Joint-space values of the PRRR arm: d1 (prismatic Z), then three revolute joints.
#include <array>
#include <cstddef>
#include <string_view>

namespace scara::robot {

inline constexpr std::size_t kJointCount = 4;

//! Index of a joint in every per-joint array, in chain order.
enum class JointId : std::size_t { d1 = 0, theta2 = 1, theta3 = 2, theta4 = 3 };

inline constexpr std::array<std::string_view, kJointCount> kJointNames = {"d1", "theta2", "theta3",
                                                                          "theta4"};

inline std::string_view joint_name(JointId j) { return kJointNames[static_cast<std::size_t>(j)]; }

//! A joint configuration: d1 in mm, the revolute joints in radians.
struct JointVector {
  double d1_mm = 0;
  double theta2_rad = 0;
  double theta3_rad = 0;
  double theta4_rad = 0;

  //! The joint's value in its native unit (mm for d1, rad for the others).
  double operator[](JointId j) const { return as_array()[static_cast<std::size_t>(j)]; }
  std::array<double, kJointCount> as_array() const {
    return {d1_mm, theta2_rad, theta3_rad, theta4_rad};
  }
  static JointVector from_array(const std::array<double, kJointCount>& q) {
    return {q[0], q[1], q[2], q[3]};
  }
};

//! Tool pose in the base frame: position in mm, orientation phi about z in radians.
struct ToolPose {
  double x_mm = 0;
  double y_mm = 0;
  double z_mm = 0;
  double phi_rad = 0;
};

//! Elbow branch: positive means theta3 >= 0 (the paper's eq. 8-16), negative its mirror.
enum class Elbow { positive, negative };

}  // namespace scara::robot
