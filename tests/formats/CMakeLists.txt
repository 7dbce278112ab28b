add_library(scara_formats_test_programs STATIC test_programs.cpp)
target_link_libraries(scara_formats_test_programs PUBLIC scara::formats scara::robot PRIVATE scara_warnings)
target_include_directories(scara_formats_test_programs PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(scara_formats_test_programs PRIVATE SCARA_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/samples")

add_executable(formats_tests
  csv_and_file_test.cpp
  jprog_test.cpp
  svg_test.cpp)
target_link_libraries(formats_tests PRIVATE scara::formats scara_formats_test_programs GTest::gtest_main scara_warnings)
gtest_discover_tests(formats_tests)

# libFuzzer target for the JPROG reader: only with clang (CI builds with g++ and skips it).
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  option(SCARA_BUILD_FUZZ "Build the libFuzzer targets (clang only)" ON)
  if(SCARA_BUILD_FUZZ)
    add_executable(jprog_fuzz jprog_fuzz.cpp)
    target_compile_options(jprog_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(jprog_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(jprog_fuzz PRIVATE scara::formats scara_warnings)
  endif()
endif()
