# Tests of scara::executor; the pty tests run the simulator and the executor over a real openpty.
add_executable(executor_tests
  protocol_test.cpp)
target_link_libraries(executor_tests PRIVATE scara::executor GTest::gtest_main scara_warnings)
gtest_discover_tests(executor_tests)
