#pragma once
// Strict reader of the robot description YAML (the edge of robot/: the only I/O it does).
#include <string>

#include "robot/description.hpp"
#include "base/expected.hpp"

namespace scara::robot {

//! Why a description was refused: the key path, the 1-based line (0 if unknown) and the problem.
struct DescriptionError {
  std::string source;  //!< file name or "<string>"
  std::string key;     //!< e.g. "joints.theta2.limits.min_deg"
  int line = 0;
  std::string message;

  //! "scara.yaml:12: joints.theta2.limits.min_deg: must be less than max_deg"
  std::string describe() const;
};

Expected<RobotDescription, DescriptionError> parse_robot_description(const std::string& yaml_text,
                                                                     const std::string& source);
Expected<RobotDescription, DescriptionError> load_robot_description(const std::string& path);

}  // namespace scara::robot
