# scara-verify: synthetic after-photos (the vision test kit's renderer), the measurement, the CLI.
add_library(scara_verify_testkit STATIC after_photo.cpp)
target_include_directories(scara_verify_testkit PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(scara_verify_testkit PUBLIC scara_vision_testkit PRIVATE scara_warnings)

add_executable(verify_tests verify_photo_test.cpp scara_verify_cli_test.cpp centerline_mode_test.cpp centerline_cli_test.cpp)
target_link_libraries(verify_tests PRIVATE scara_verify_testkit GTest::gtest_main scara_warnings)
target_compile_definitions(verify_tests PRIVATE SCARA_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/samples")
gtest_discover_tests(verify_tests)

# The log mode on scara-sim runs: scara-exec --sim streams in real time on a pty, so these run
# alone, and in one process, which streams the clean run once for the three tests that read it.
add_executable(verify_log_tests verify_log_test.cpp)
target_link_libraries(verify_log_tests PRIVATE scara_verify_testkit GTest::gtest_main scara_warnings)
target_compile_definitions(verify_log_tests PRIVATE
  SCARA_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/samples"
  SCARA_EXEC_EXE="$<TARGET_FILE:scara-exec>")
add_dependencies(verify_log_tests scara-exec)
add_test(NAME verify_log_tests COMMAND verify_log_tests)
set_tests_properties(verify_log_tests PROPERTIES RESOURCE_LOCK scara_pty COST 40)

# A synthetic after-photo with its calibration and camera (for trying scara-verify, and its benchmark):
#   scara-make-after-photo PROG.jprog R.yaml OUT_DIR [DX_MM DY_MM]
add_executable(scara-make-after-photo make_after_photo_main.cpp)
target_link_libraries(scara-make-after-photo PRIVATE scara_verify_testkit scara_warnings)

# The line-art sample photo (samples/photos/line-art.jpg):  scara-make-line-art SAMPLES_DIR
add_executable(scara-make-line-art make_line_art_main.cpp)
target_link_libraries(scara-make-line-art PRIVATE scara_verify_testkit scara_warnings)
