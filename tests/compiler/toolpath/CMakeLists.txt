# Toolpath tests (ordering, ring index, toolpath CSV) link the planning objects, which hold the
# toolpath's sources, and the robot library only (no OpenCV).
add_executable(toolpath_tests
  ordering_test.cpp
  ring_index_test.cpp
  toolpath_csv_test.cpp)
target_link_libraries(toolpath_tests PRIVATE scara_planning_objects scara::robot GTest::gtest_main scara_warnings)
gtest_discover_tests(toolpath_tests)
