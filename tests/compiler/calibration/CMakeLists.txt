# Calibration from drawn marks: the marks program and synthetic photos of the drawn marks.
add_executable(marks_tests calib_cli.cpp marks_photo.cpp marks_calibration_test.cpp target_calibration_test.cpp arm_calibration_test.cpp)
target_link_libraries(marks_tests PRIVATE scara_vision_testkit GTest::gtest_main scara_warnings)
target_compile_definitions(marks_tests PRIVATE
  SCARA_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/samples"
  SCARA_CALIB_EXE="$<TARGET_FILE:scara-calib>"
  SCARA_PROG_EXE="$<TARGET_FILE:scara-prog>"
  SCARA_EXEC_EXE="$<TARGET_FILE:scara-exec>"
  SCARA_VERIFY_EXE="$<TARGET_FILE:scara-verify>")
add_dependencies(marks_tests scara-calib scara-prog scara-exec scara-verify)
gtest_discover_tests(marks_tests)
