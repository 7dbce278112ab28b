# compiler/toolpath and compiler/planning: rings in mm to a toolpath, then to the timed joint program.
# No OpenCV here: the sources are an object library (so planning tests build without the vision
# stage) whose objects go into scara_compiler.
add_library(scara_planning_objects OBJECT
  ${CMAKE_CURRENT_LIST_DIR}/toolpath/toolpath_csv.cpp
  ${CMAKE_CURRENT_LIST_DIR}/toolpath/placement.cpp
  ${CMAKE_CURRENT_LIST_DIR}/toolpath/ordering.cpp
  ${CMAKE_CURRENT_LIST_DIR}/toolpath/ring_index.cpp
  ${CMAKE_CURRENT_LIST_DIR}/planning/plan_options.cpp
  ${CMAKE_CURRENT_LIST_DIR}/planning/ring_pose.cpp
  ${CMAKE_CURRENT_LIST_DIR}/planning/draw_path.cpp
  ${CMAKE_CURRENT_LIST_DIR}/planning/time_optimal.cpp
  ${CMAKE_CURRENT_LIST_DIR}/planning/penup_move.cpp
  ${CMAKE_CURRENT_LIST_DIR}/planning/over_drawn.cpp
  ${CMAKE_CURRENT_LIST_DIR}/planning/penup_costs.cpp
  ${CMAKE_CURRENT_LIST_DIR}/planning/trajectory.cpp
  ${CMAKE_CURRENT_LIST_DIR}/planning/sampling.cpp
  ${CMAKE_CURRENT_LIST_DIR}/planning/tick_choice.cpp
  ${CMAKE_CURRENT_LIST_DIR}/planning/program_figures.cpp
  ${CMAKE_CURRENT_LIST_DIR}/planning/failure.cpp
  ${CMAKE_CURRENT_LIST_DIR}/planning/plan_inputs.cpp
  ${CMAKE_CURRENT_LIST_DIR}/planning/plan_order.cpp
  ${CMAKE_CURRENT_LIST_DIR}/planning/plan_motions.cpp
  ${CMAKE_CURRENT_LIST_DIR}/planning/plan_report_text.cpp
  ${CMAKE_CURRENT_LIST_DIR}/planning/plan.cpp)
target_include_directories(scara_planning_objects PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(scara_planning_objects
  PUBLIC scara::formats scara::robot scara::geometry
  PRIVATE scara_warnings)
target_sources(scara_compiler PRIVATE $<TARGET_OBJECTS:scara_planning_objects>)
