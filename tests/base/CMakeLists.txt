add_executable(base_tests number_text_test.cpp)
target_link_libraries(base_tests PRIVATE scara::base GTest::gtest_main scara_warnings)
gtest_discover_tests(base_tests)
