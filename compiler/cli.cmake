# compiler/cli: scara-prog and scara-cc (their mains are in tools/); the logic is in small files
# in compiler/cli/. The review tool's objects need only formats and robot (no OpenCV, no CGAL),
# so scara-prog links them directly and stays small; they also go into scara_compiler.
add_library(scara_prog_objects OBJECT
  ${CMAKE_CURRENT_LIST_DIR}/cli/program_diff.cpp
  ${CMAKE_CURRENT_LIST_DIR}/cli/program_info.cpp
  ${CMAKE_CURRENT_LIST_DIR}/cli/plot_decimate.cpp
  ${CMAKE_CURRENT_LIST_DIR}/cli/program_plot.cpp
  ${CMAKE_CURRENT_LIST_DIR}/cli/program_signals.cpp
  ${CMAKE_CURRENT_LIST_DIR}/cli/report_assets.cpp
  ${CMAKE_CURRENT_LIST_DIR}/cli/report_chart.cpp
  ${CMAKE_CURRENT_LIST_DIR}/cli/report_command.cpp
  ${CMAKE_CURRENT_LIST_DIR}/cli/report_comparison_section.cpp
  ${CMAKE_CURRENT_LIST_DIR}/cli/report_html.cpp
  ${CMAKE_CURRENT_LIST_DIR}/cli/report_inputs.cpp
  ${CMAKE_CURRENT_LIST_DIR}/cli/report_page.cpp
  ${CMAKE_CURRENT_LIST_DIR}/cli/report_program_sections.cpp
  ${CMAKE_CURRENT_LIST_DIR}/cli/report_run_sections.cpp
  ${CMAKE_CURRENT_LIST_DIR}/cli/report_toolpath.cpp
  ${CMAKE_CURRENT_LIST_DIR}/cli/scara_prog.cpp)
target_include_directories(scara_prog_objects PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(scara_prog_objects
  PUBLIC scara::formats scara::robot Boost::program_options
  PRIVATE scara_warnings)
target_sources(scara_compiler PRIVATE $<TARGET_OBJECTS:scara_prog_objects>)

target_link_libraries(scara_compiler PUBLIC Boost::program_options)

# scara-cc: its logic is compiled into scara_compiler (it needs the vision and planning stages).
target_sources(scara_compiler PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/cli/batch.cpp
  ${CMAKE_CURRENT_LIST_DIR}/cli/compile_job.cpp
  ${CMAKE_CURRENT_LIST_DIR}/cli/failure_exit_codes.cpp
  ${CMAKE_CURRENT_LIST_DIR}/cli/preview.cpp
  ${CMAKE_CURRENT_LIST_DIR}/cli/scara_cc.cpp)
# scara-calib: its logic is compiled into scara_compiler (it needs the calibration and planning stages).
target_sources(scara_compiler PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/cli/marks_program.cpp
  ${CMAKE_CURRENT_LIST_DIR}/cli/scara_calib.cpp
  ${CMAKE_CURRENT_LIST_DIR}/cli/scara_calib_arm.cpp
  ${CMAKE_CURRENT_LIST_DIR}/cli/scara_calib_marks.cpp
  ${CMAKE_CURRENT_LIST_DIR}/cli/scara_calib_target.cpp
  ${CMAKE_CURRENT_LIST_DIR}/cli/scara_calib_options.cpp)
