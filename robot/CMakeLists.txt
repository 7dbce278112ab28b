add_library(scara_robot STATIC
  description_write.cpp
  description_yaml.cpp
  kinematics.cpp
  program_check.cpp
  servo_conversion.cpp
  servo_model.cpp)
add_library(scara::robot ALIAS scara_robot)
target_include_directories(scara_robot PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(scara_robot
  PUBLIC scara::base Eigen3::Eigen
  PRIVATE yaml-cpp scara_warnings)
target_compile_features(scara_robot PUBLIC cxx_std_20)

# scara-robot's command line (its main is in tools/): a target of its own, so the library needs no
# option parser.
add_library(scara_robot_cli STATIC scara_robot.cpp)
target_link_libraries(scara_robot_cli PUBLIC scara::robot PRIVATE Boost::program_options scara_warnings)
