# compiler/outline: the vision stage's outlines in robot mm (mapped, oriented, simplified), and their CSV.
target_sources(scara_compiler PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/outline/outlines_mm.cpp
  ${CMAKE_CURRENT_LIST_DIR}/outline/rings_csv.cpp
  ${CMAKE_CURRENT_LIST_DIR}/outline/strokes_mm.cpp)
