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

add_executable(scara-robot scara_robot_main.cpp)
target_link_libraries(scara-robot PRIVATE scara::robot scara::formats Boost::program_options scara_warnings)
