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

# The plane mapping's fit, the calibration files and scara-calib's point and chessboard modes.
add_executable(calibration_tests calibration_fit_test.cpp calibration_files_test.cpp run_scara_calib_test.cpp)
target_link_libraries(calibration_tests PRIVATE scara::compiler GTest::gtest_main scara_warnings)
target_compile_definitions(calibration_tests PRIVATE
  SCARA_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/samples"
  SCARA_CALIB_EXE="$<TARGET_FILE:scara-calib>")
add_dependencies(calibration_tests scara-calib)
gtest_discover_tests(calibration_tests)

# The calibration readers alone (no CGAL, no vision): plane calibration, camera model, point CSV.
find_package(OpenCV 4 REQUIRED COMPONENTS core calib3d)
foreach(reader calibration_yaml camera_yaml point_csv)
  scara_add_fuzzer(${reader}_fuzz SOURCES ${reader}_fuzz.cpp
    ${PROJECT_SOURCE_DIR}/compiler/calibration/calibration_files.cpp
    ${PROJECT_SOURCE_DIR}/compiler/calibration/calibration_fit.cpp
    ${PROJECT_SOURCE_DIR}/compiler/camera/plane_mapping.cpp
    ${PROJECT_SOURCE_DIR}/compiler/camera/lens.cpp
    ${PROJECT_SOURCE_DIR}/compiler/calibration/point_pairs_csv.cpp
    ${PROJECT_SOURCE_DIR}/compiler/camera/tone_curve.cpp
    LIBRARIES scara::formats scara::robot yaml-cpp ${OpenCV_LIBS})
  if(TARGET ${reader}_fuzz)
    target_include_directories(${reader}_fuzz PRIVATE ${PROJECT_SOURCE_DIR})
  endif()
endforeach()
