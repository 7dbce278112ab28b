# Planning tests link the planning objects and the robot library only (no OpenCV).
add_executable(planning_tests
  open_path_test.cpp
  over_drawn_test.cpp
  plan_options_test.cpp
  plan_test.cpp
  penup_costs_test.cpp
  penup_move_test.cpp
  tick_choice_test.cpp
  time_optimal_test.cpp)
target_link_libraries(planning_tests PRIVATE scara_planning_objects scara::robot GTest::gtest_main scara_warnings)
target_compile_definitions(planning_tests PRIVATE SCARA_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/samples")
gtest_discover_tests(planning_tests)

if(SCARA_BUILD_BENCHMARKS)
  add_executable(planning_bench planning_bench.cpp)
  target_link_libraries(planning_bench PRIVATE scara_planning_objects scara::robot benchmark::benchmark scara_warnings)
  target_compile_definitions(planning_bench PRIVATE SCARA_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/samples")
  add_executable(planning_figures planning_figures_main.cpp)
  target_link_libraries(planning_figures PRIVATE scara_planning_objects scara::robot scara_warnings)
  target_compile_definitions(planning_figures PRIVATE SCARA_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/samples")
endif()

if(SCARA_BUILD_BENCHMARKS)
  add_executable(planning_program_path_error program_path_error_main.cpp)
  target_link_libraries(planning_program_path_error PRIVATE scara_planning_objects scara::formats scara::robot scara_warnings)
endif()
