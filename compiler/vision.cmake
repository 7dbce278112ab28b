# Vision and calibration stage of scara::compiler, and the scara-calib CLI.
target_sources(scara_compiler PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/calibration/arm_fit.cpp
  ${CMAKE_CURRENT_LIST_DIR}/calibration/calibration_fit.cpp
  ${CMAKE_CURRENT_LIST_DIR}/calibration/calibration_files.cpp
  ${CMAKE_CURRENT_LIST_DIR}/calibration/calibration_mapping.cpp
  ${CMAKE_CURRENT_LIST_DIR}/calibration/chessboard.cpp
  ${CMAKE_CURRENT_LIST_DIR}/calibration/tone_curve.cpp
  ${CMAKE_CURRENT_LIST_DIR}/calibration/chessboard_tone.cpp
  ${CMAKE_CURRENT_LIST_DIR}/calibration/point_pairs_csv.cpp
  ${CMAKE_CURRENT_LIST_DIR}/calibration/fit_judgement.cpp
  ${CMAKE_CURRENT_LIST_DIR}/calibration/fit_report_text.cpp
  ${CMAKE_CURRENT_LIST_DIR}/calibration/line_fit.cpp
  ${CMAKE_CURRENT_LIST_DIR}/calibration/marks_layout.cpp
  ${CMAKE_CURRENT_LIST_DIR}/calibration/marks_program.cpp
  ${CMAKE_CURRENT_LIST_DIR}/calibration/marks_detect.cpp
  ${CMAKE_CURRENT_LIST_DIR}/calibration/marks_match.cpp
  ${CMAKE_CURRENT_LIST_DIR}/calibration/scara_calib_arm.cpp
  ${CMAKE_CURRENT_LIST_DIR}/calibration/scara_calib_marks.cpp
  ${CMAKE_CURRENT_LIST_DIR}/calibration/target_pattern.cpp
  ${CMAKE_CURRENT_LIST_DIR}/calibration/target_detect.cpp
  ${CMAKE_CURRENT_LIST_DIR}/calibration/scara_calib_target.cpp
  ${CMAKE_CURRENT_LIST_DIR}/calibration/scara_calib_options.cpp
  ${CMAKE_CURRENT_LIST_DIR}/vision/mask.cpp
  ${CMAKE_CURRENT_LIST_DIR}/vision/subpixel_edges.cpp
  ${CMAKE_CURRENT_LIST_DIR}/vision/thin_bars.cpp
  ${CMAKE_CURRENT_LIST_DIR}/vision/edge_crossing.cpp
  ${CMAKE_CURRENT_LIST_DIR}/vision/corner_edges.cpp
  ${CMAKE_CURRENT_LIST_DIR}/vision/corner_sharpening.cpp
  ${CMAKE_CURRENT_LIST_DIR}/vision/edge_lines.cpp
  ${CMAKE_CURRENT_LIST_DIR}/vision/corner_model.cpp
  ${CMAKE_CURRENT_LIST_DIR}/vision/normal_cdf.cpp
  ${CMAKE_CURRENT_LIST_DIR}/vision/wedge_fit.cpp
  ${CMAKE_CURRENT_LIST_DIR}/vision/fillet_fit.cpp
  ${CMAKE_CURRENT_LIST_DIR}/vision/mid_level_mask.cpp
  ${CMAKE_CURRENT_LIST_DIR}/vision/object_rings.cpp
  ${CMAKE_CURRENT_LIST_DIR}/vision/threshold_check.cpp
  ${CMAKE_CURRENT_LIST_DIR}/vision/lost_features.cpp
  ${CMAKE_CURRENT_LIST_DIR}/vision/missed_features.cpp
  ${CMAKE_CURRENT_LIST_DIR}/vision/harris_outline.cpp
  ${CMAKE_CURRENT_LIST_DIR}/vision/photo_file.cpp
  ${CMAKE_CURRENT_LIST_DIR}/vision/photo_file_jpeg.cpp
  ${CMAKE_CURRENT_LIST_DIR}/vision/photo_file_png.cpp
  ${CMAKE_CURRENT_LIST_DIR}/vision/photo_file_tiff.cpp
  ${CMAKE_CURRENT_LIST_DIR}/vision/photo_file_webp.cpp
  ${CMAKE_CURRENT_LIST_DIR}/vision/parallel_work.cpp
  ${CMAKE_CURRENT_LIST_DIR}/vision/pipeline.cpp
  ${CMAKE_CURRENT_LIST_DIR}/vision/vision_failure.cpp
  ${CMAKE_CURRENT_LIST_DIR}/vision/vision_options.cpp
  ${CMAKE_CURRENT_LIST_DIR}/vision/rings_csv.cpp
  ${CMAKE_CURRENT_LIST_DIR}/vision/skeleton_graph.cpp
  ${CMAKE_CURRENT_LIST_DIR}/vision/stroke_corners.cpp
  ${CMAKE_CURRENT_LIST_DIR}/vision/stroke_assembly.cpp
  ${CMAKE_CURRENT_LIST_DIR}/vision/strokes.cpp
  ${CMAKE_CURRENT_LIST_DIR}/vision/centerline_outlines.cpp)
target_link_libraries(scara_compiler PRIVATE yaml-cpp)

add_executable(scara-calib ${CMAKE_CURRENT_LIST_DIR}/calibration/scara_calib_main.cpp)
target_link_libraries(scara-calib PRIVATE scara::compiler Boost::program_options scara_warnings)
set_target_properties(scara-calib PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
