# Tests of compiler/cli: scara-prog's logic in-process, and (with scara-cc) the golden programs.
add_executable(cli_prog_tests
  program_diff_test.cpp
  scara_prog_test.cpp)
target_link_libraries(cli_prog_tests PRIVATE scara_prog_objects scara_formats_test_programs GTest::gtest_main scara_warnings)
target_compile_definitions(cli_prog_tests PRIVATE SCARA_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/samples")
gtest_discover_tests(cli_prog_tests)

add_executable(cli_cc_tests scara_cc_test.cpp)
target_link_libraries(cli_cc_tests PRIVATE scara::compiler GTest::gtest_main scara_warnings)
target_compile_definitions(cli_cc_tests PRIVATE SCARA_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/samples")
gtest_discover_tests(cli_cc_tests)
