# compiler/calibration: fitting the plane mapping, the lens and the arm; finding marks and targets; the files.
target_sources(scara_compiler PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/calibration/arm_fit.cpp
  ${CMAKE_CURRENT_LIST_DIR}/calibration/calibration_fit.cpp
  ${CMAKE_CURRENT_LIST_DIR}/calibration/calibration_files.cpp
  ${CMAKE_CURRENT_LIST_DIR}/calibration/chessboard.cpp
  ${CMAKE_CURRENT_LIST_DIR}/calibration/chessboard_tone.cpp
  ${CMAKE_CURRENT_LIST_DIR}/calibration/point_pairs_csv.cpp
  ${CMAKE_CURRENT_LIST_DIR}/calibration/fit_judgement.cpp
  ${CMAKE_CURRENT_LIST_DIR}/calibration/fit_report_text.cpp
  ${CMAKE_CURRENT_LIST_DIR}/calibration/line_fit.cpp
  ${CMAKE_CURRENT_LIST_DIR}/calibration/marks_cover.cpp
  ${CMAKE_CURRENT_LIST_DIR}/calibration/marks_layout.cpp
  ${CMAKE_CURRENT_LIST_DIR}/calibration/marks_detect.cpp
  ${CMAKE_CURRENT_LIST_DIR}/calibration/marks_match.cpp
  ${CMAKE_CURRENT_LIST_DIR}/calibration/target_pattern.cpp
  ${CMAKE_CURRENT_LIST_DIR}/calibration/target_detect.cpp)
target_link_libraries(scara_compiler PRIVATE yaml-cpp)
