#pragma once
// The reference robot for tests, loaded from samples/robot/scara.yaml.
#include <gtest/gtest.h>

#include <string>

#include "robot/description_yaml.hpp"

namespace scara::robot::testing {

inline std::string reference_robot_path() { return std::string(SCARA_SAMPLES_DIR) + "/robot/scara.yaml"; }

inline const RobotDescription& reference_robot() {
  static const RobotDescription robot = [] {
    auto r = load_robot_description(reference_robot_path());
    if (!r) throw std::runtime_error(r.error().describe());
    return *r;
  }();
  return robot;
}

}  // namespace scara::robot::testing
