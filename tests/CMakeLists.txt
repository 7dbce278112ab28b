# Each folder of tests/ mirrors a library and owns its CMakeLists.txt (tests and benchmarks).
find_package(GTest REQUIRED)
include(GoogleTest)
if(SCARA_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# libFuzzer targets, one per reader: only with clang (CI builds with g++ and skips them). For
# coverage-guided runs instrument the libraries too:
#   cmake -S . -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DSCARA_BUILD_FUZZ=ON \
#         -DCMAKE_CXX_FLAGS=-fsanitize=fuzzer-no-link,address,undefined
#   ninja -C build-fuzz robot_yaml_fuzz && build-fuzz/tests/robot/robot_yaml_fuzz -max_total_time=300
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  option(SCARA_BUILD_FUZZ "Build the libFuzzer targets (clang only)" ON)
endif()
function(scara_add_fuzzer name)
  if(NOT (CMAKE_CXX_COMPILER_ID MATCHES "Clang" AND SCARA_BUILD_FUZZ))
    return()
  endif()
  cmake_parse_arguments(FUZZ "" "" "SOURCES;LIBRARIES" ${ARGN})
  add_executable(${name} ${FUZZ_SOURCES})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${name} PRIVATE ${FUZZ_LIBRARIES} scara_warnings)
endfunction()

set(scara_test_dirs base robot formats executor)
if(SCARA_BUILD_COMPILER)
  list(APPEND scara_test_dirs geometry compiler)
endif()
foreach(dir IN LISTS scara_test_dirs)
  add_subdirectory(${dir})
endforeach()

# Every include points down the folders' layers (no cycle, nothing upward): include_layers.cmake.
add_test(NAME include_layers COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/include_layers.cmake)
# ... and no two folders include each other, at any depth.
add_test(NAME folder_cycles COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/folder_cycles_test.sh ${PROJECT_SOURCE_DIR})
