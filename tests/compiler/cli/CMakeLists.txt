# Tests of compiler/cli: scara-prog's logic in-process, and (with scara-cc) the golden programs.
add_executable(cli_prog_tests
  program_diff_test.cpp
  scara_prog_test.cpp)
target_link_libraries(cli_prog_tests PRIVATE scara_prog_objects scara_formats_test_programs GTest::gtest_main scara_warnings)
target_compile_definitions(cli_prog_tests PRIVATE SCARA_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/samples")
gtest_discover_tests(cli_prog_tests)

add_executable(cli_cc_tests scara_cc_test.cpp failure_exit_codes_test.cpp)
find_package(OpenCV 4 REQUIRED COMPONENTS imgcodecs)  # the tests write their photos
target_link_libraries(cli_cc_tests PRIVATE scara::compiler opencv_imgcodecs GTest::gtest_main scara_warnings)
target_compile_definitions(cli_cc_tests PRIVATE SCARA_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/samples")
gtest_discover_tests(cli_cc_tests)

# Careless and hostile use of scara-cc, scara-prog, scara-calib and scara-robot from the shell.
add_test(NAME cli_hostile_inputs
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/hostile_inputs_test.sh $<TARGET_FILE_DIR:scara-cc>
          $<TARGET_FILE_DIR:scara-robot> ${PROJECT_SOURCE_DIR}/samples)
set_tests_properties(cli_hostile_inputs PROPERTIES ENVIRONMENT "SCARA_SANITIZED=$<BOOL:${SCARA_SANITIZE}>")

# Property: no damaged input file and no out-of-range option value gives exit 70 (about 640 runs).
add_test(NAME cli_no_internal_error
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/no_internal_error_test.sh $<TARGET_FILE_DIR:scara-cc>
          $<TARGET_FILE_DIR:scara-robot> ${PROJECT_SOURCE_DIR}/samples)
set_tests_properties(cli_no_internal_error PROPERTIES COST 30)  # one of the longest: start it early

# Golden programs: one ctest golden_NAME per line of samples/golden/cases.txt
#   NAME | PHOTO (under samples/) | CALIB (under samples/) | scara-cc options [| ROBOT (under samples/)]
# Regenerate: UPDATE_GOLDEN=1 ctest -R golden   or   cmake --build BUILD --target golden-update
set(golden_cases ${PROJECT_SOURCE_DIR}/samples/golden/cases.txt)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${golden_cases})
file(STRINGS ${golden_cases} golden_lines REGEX "^[^#].*\\|")
if(NOT golden_lines)
  message(FATAL_ERROR "${golden_cases} lists no golden case")
endif()
add_custom_target(golden-update)
foreach(line IN LISTS golden_lines)
  string(REPLACE "|" ";" fields "${line}")
  list(LENGTH fields field_count)
  if(NOT field_count EQUAL 4 AND NOT field_count EQUAL 5)
    message(FATAL_ERROR "${golden_cases}: '${line}' needs 4 or 5 fields separated by |")
  endif()
  set(parts "")
  foreach(field IN LISTS fields)
    string(STRIP "${field}" field)
    list(APPEND parts "${field}")
  endforeach()
  list(GET parts 0 name)
  list(GET parts 1 photo)
  list(GET parts 2 calib)
  list(GET parts 3 options)
  set(robot robot/scara.yaml)
  if(field_count EQUAL 5)
    list(GET parts 4 robot)
  endif()
  set(golden_args
    -DSCARA_CC=$<TARGET_FILE:scara-cc> -DSCARA_PROG=$<TARGET_FILE:scara-prog>
    -DSAMPLES=${PROJECT_SOURCE_DIR}/samples -DNAME=${name} -DPHOTO=${photo} -DCALIB=${calib}
    "-DOPTIONS=${options}" -DROBOT=${robot} -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/golden)
  add_test(NAME golden_${name} COMMAND ${CMAKE_COMMAND} ${golden_args} -P ${CMAKE_CURRENT_SOURCE_DIR}/golden.cmake)
  add_custom_command(TARGET golden-update POST_BUILD
    COMMAND ${CMAKE_COMMAND} ${golden_args} -DUPDATE=1 -P ${CMAKE_CURRENT_SOURCE_DIR}/golden.cmake VERBATIM)
endforeach()
add_dependencies(golden-update scara-cc scara-prog)
# The golden check itself: a compile with another option must be reported with the diff summary.
add_test(NAME cli_reference_program_mismatch_is_reported
  COMMAND ${CMAKE_COMMAND} -DSCARA_CC=$<TARGET_FILE:scara-cc> -DSCARA_PROG=$<TARGET_FILE:scara-prog>
    -DSAMPLES=${PROJECT_SOURCE_DIR}/samples -DNAME=part-with-hole -DPHOTO=photos/part-with-hole.jpg
    -DCALIB=calib/reference-camera.yaml "-DOPTIONS=--feed 19" -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/mismatch
    -DGOLDEN_FILE=${PROJECT_SOURCE_DIR}/samples/golden/part-with-hole.jprog -P ${CMAKE_CURRENT_SOURCE_DIR}/golden.cmake)
set_tests_properties(cli_reference_program_mismatch_is_reported PROPERTIES
  PASS_REGULAR_EXPRESSION "differs.*option plan[.]feed: 20[.]000 -> 19[.]000.*max tool deviation")

if(SCARA_BUILD_BENCHMARKS)
  # The floor of bench_scara_cc.sh: decode, threshold and trace only, linked like scara-cc.
  add_executable(scara-cc-floor cc_floor_main.cpp)
  target_link_libraries(scara-cc-floor PRIVATE scara::compiler scara_warnings)
endif()

# scara-prog report: in-process tests, and the pages rendered in headless Chromium (setup.sh
# installs it); the browser test streams a golden program on the simulator for a run log, so it
# runs alone, and keeps its screenshots in report-artefacts/.
add_library(scara_report_test_programs STATIC report_test_programs.cpp)
target_link_libraries(scara_report_test_programs PUBLIC scara::formats scara::robot PRIVATE scara_warnings)
target_include_directories(scara_report_test_programs PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
add_executable(cli_report_tests report_test.cpp)
target_link_libraries(cli_report_tests PRIVATE scara_prog_objects scara_report_test_programs scara_formats_test_programs
  GTest::gtest_main scara_warnings)
target_compile_definitions(cli_report_tests PRIVATE SCARA_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/samples")
gtest_discover_tests(cli_report_tests)
if(SCARA_BUILD_BENCHMARKS)
  # The long program of bench_report.sh.
  add_executable(report-bench-program report_bench_program_main.cpp)
  target_link_libraries(report-bench-program PRIVATE scara_report_test_programs scara_formats_test_programs scara_warnings)
endif()
add_executable(cli_report_browser_tests report_browser_test.cpp)
target_link_libraries(cli_report_browser_tests PRIVATE scara_prog_objects GTest::gtest_main scara_warnings)
target_compile_definitions(cli_report_browser_tests PRIVATE SCARA_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/samples"
  SCARA_EXEC_PATH="$<TARGET_FILE:scara-exec>" SCARA_REPORT_ARTEFACTS="${CMAKE_CURRENT_BINARY_DIR}/report-artefacts")
add_dependencies(cli_report_browser_tests scara-exec)
gtest_discover_tests(cli_report_browser_tests PROPERTIES TIMEOUT 300)
# scara-prog stays small: neither OpenCV nor CGAL's GMP/MPFR among its shared libraries.
add_test(NAME cli_scara_prog_links_neither_opencv_nor_cgal COMMAND ldd $<TARGET_FILE:scara-prog>)
set_tests_properties(cli_scara_prog_links_neither_opencv_nor_cgal PROPERTIES
  PASS_REGULAR_EXPRESSION "libc[.]so" FAIL_REGULAR_EXPRESSION "opencv|libgmp|libmpfr")
scara_add_fuzzer(config_fuzz SOURCES config_fuzz.cpp LIBRARIES scara::compiler)
