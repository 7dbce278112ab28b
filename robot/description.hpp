#pragma once
// The robot description: links, joints, limits and servos of one arm (documented in README.md).
// Inside the code lengths are mm and angles radians; degrees exist only in the YAML file.
#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "robot/joints.hpp"
#include "robot/servo_model.hpp"

namespace scara::robot {

//! Link lengths of the paper's Table 1: l1 axis 1 to axis 2, l2, l3, l4 axis 4 to the tool point.
struct Links {
  double l1_mm = 0;
  double l2_mm = 0;
  double l3_mm = 0;
  double l4_mm = 0;
};

enum class JointType { prismatic, revolute };

//! Limits in the joint's native unit: mm, mm/s, mm/s^2 for d1; rad, rad/s, rad/s^2 otherwise.
struct JointLimits {
  double min = 0;
  double max = 0;
  double velocity = 0;
  double acceleration = 0;
  double following_error = 0;  //!< largest allowed |goal - present| while streaming
};

enum class ServoMode { joint, multi_turn };

struct ServoConfig {
  const ServoModel* model = nullptr;
  int id = 0;                       //!< bus ID, 0..253
  ServoMode mode = ServoMode::joint;
  double zero_tick = 0;             //!< tick at joint value 0; fractional after an arm calibration
  int sign = 1;                     //!< +1 or -1: tick direction against the joint direction
};

struct JointDescription {
  JointType type = JointType::revolute;
  double lead_mm_per_rev = 0;  //!< prismatic only: d1 advance per motor revolution (eq. 7)
  JointLimits limits;
  ServoConfig servo;
};

//! Optional pen heights on the prismatic axis (d1 values).
struct PenHeights {
  double draw_z_mm = 0;
  double travel_z_mm = 0;
  std::optional<double> clearance_mm;  //!< height above draw z where the pen clears the paper
};

struct BusConfig {
  int baud_rate = 1000000;  //!< bps on the Dynamixel bus
  Protocol protocol = Protocol::v1;  //!< what every servo on it speaks (from their models)
};

struct RobotDescription {
  std::string name;
  Links links;
  std::array<JointDescription, kJointCount> joints;
  BusConfig bus;
  std::optional<PenHeights> pen;
  std::string canonical_form;  //!< the text the fingerprint hashes (see fingerprint())
  std::string fingerprint;     //!< SHA-256 hex of canonical_form

  const JointDescription& joint(JointId j) const { return joints[static_cast<std::size_t>(j)]; }
};

}  // namespace scara::robot
