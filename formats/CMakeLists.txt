# scara::formats: every file format (owned by the programs issue).
add_library(scara_formats INTERFACE)
add_library(scara::formats ALIAS scara_formats)
target_include_directories(scara_formats INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(scara_formats INTERFACE scara::robot)
