#pragma once
// The reference robot (samples/robot/scara.yaml) for planning tests.
#include <stdexcept>
#include <string>

#include "robot/description_yaml.hpp"

namespace scara::compiler::testing {

inline const robot::RobotDescription& reference_robot() {
  static const robot::RobotDescription robot = [] {
    auto r = robot::load_robot_description(std::string(SCARA_SAMPLES_DIR) + "/robot/scara.yaml");
    if (!r) throw std::runtime_error(r.error().describe());
    return *r;
  }();
  return robot;
}

}  // namespace scara::compiler::testing
