add_executable(robot_tests
  description_write_test.cpp
  description_yaml_test.cpp
  kinematics_test.cpp
  program_check_test.cpp
  servo_conversion_test.cpp
  units_test.cpp)
target_link_libraries(robot_tests PRIVATE scara::robot GTest::gtest_main scara_warnings)
target_compile_definitions(robot_tests PRIVATE SCARA_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/samples")
gtest_discover_tests(robot_tests)

add_test(NAME scara_robot_cli
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scara_robot_cli_test.sh $<TARGET_FILE:scara-robot>
          ${PROJECT_SOURCE_DIR}/samples/robot/scara.yaml)

if(SCARA_BUILD_BENCHMARKS)
  add_executable(kinematics_bench kinematics_bench.cpp)
  target_link_libraries(kinematics_bench PRIVATE scara::robot benchmark::benchmark scara_warnings)
  target_compile_definitions(kinematics_bench PRIVATE SCARA_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/samples")
endif()

scara_add_fuzzer(robot_yaml_fuzz SOURCES robot_yaml_fuzz.cpp LIBRARIES scara::robot)
