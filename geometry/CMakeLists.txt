# scara::geometry: polygon types and CGAL wrappers (owned by the vision/geometry issue).
add_library(scara_geometry INTERFACE)
add_library(scara::geometry ALIAS scara_geometry)
target_include_directories(scara_geometry INTERFACE ${PROJECT_SOURCE_DIR})
