# scara::formats: the shared files (JPROG, program CSV, SVG) and the one atomic
# writer. Reads and writes, decides nothing. Stage-owned formats stay with their stage (formats/README.md).
# Links scara::robot only: no OpenCV, no CGAL, so the executor and scara-prog stay small.
add_library(scara_formats STATIC
  atomic_file.cpp
  jprog_reader.cpp
  jprog_syntax.cpp
  jprog_writer.cpp
  program_csv.cpp
  svg.cpp)
add_library(scara::formats ALIAS scara_formats)
target_include_directories(scara_formats PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(scara_formats PUBLIC scara::robot PRIVATE scara_warnings)
target_compile_features(scara_formats PUBLIC cxx_std_20)
