// scara-robot: inspect a robot description, forward and inverse kinematics.
#include "robot/scara_robot.hpp"
#include "tools/tool_main.hpp"

int main(int argc, char** argv) {
  return scara::tools::tool_main("scara-robot", argc, argv, scara::robot::run_scara_robot);
}
