# scara::geometry: polygon types in mm, measures, and the CGAL wrappers.
# CGAL is confined to simplify.cpp and offset.cpp (CI builds on 2 cores; keep it that way).
find_package(CGAL REQUIRED)

add_library(scara_geometry STATIC
  ring_ops.cpp
  simplify.cpp
  offset.cpp)
add_library(scara::geometry ALIAS scara_geometry)
target_include_directories(scara_geometry PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(scara_geometry PRIVATE CGAL::CGAL scara_warnings)
target_compile_features(scara_geometry PUBLIC cxx_std_20)
# CGAL 5.5's arrangement iterators cast its faces down to a type they never are (reported to CGAL
# upstream), which UBSan's vptr check stops on; the check stays on everywhere else.
if(SCARA_SANITIZE)
  set_source_files_properties(simplify.cpp offset.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=vptr)
endif()
