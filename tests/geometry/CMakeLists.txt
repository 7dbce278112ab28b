add_executable(geometry_tests
  ring_ops_test.cpp
  simplify_test.cpp
  offset_test.cpp)
target_link_libraries(geometry_tests PRIVATE scara::geometry GTest::gtest_main scara_warnings)
gtest_discover_tests(geometry_tests)
