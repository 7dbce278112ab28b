# compiler/verify: scara-verify, what the arm drew or followed against the program.
target_sources(scara_compiler PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/verify/segment_index.cpp
  ${CMAKE_CURRENT_LIST_DIR}/verify/path_error.cpp
  ${CMAKE_CURRENT_LIST_DIR}/verify/run_log_path.cpp
  ${CMAKE_CURRENT_LIST_DIR}/verify/verify_report.cpp
  ${CMAKE_CURRENT_LIST_DIR}/verify/scara_verify.cpp)
