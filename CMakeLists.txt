cmake_minimum_required(VERSION 3.25)
project(scara-cc VERSION 0.1.0 LANGUAGES CXX)

option(SCARA_WERROR "Treat compiler warnings as errors (CI sets this)" OFF)
option(SCARA_BUILD_COMPILER "Build geometry/ and compiler/ (needs OpenCV and CGAL)" ON)
option(SCARA_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SCARA_BUILD_BENCHMARKS "Build the benchmarks (Google Benchmark)" ON)
option(SCARA_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer (own build folder)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Warnings for every project target, linked privately.
add_library(scara_warnings INTERFACE)
target_compile_options(scara_warnings INTERFACE -Wall -Wextra -Wpedantic
  $<$<BOOL:${SCARA_WERROR}>:-Werror>)
target_compile_features(scara_warnings INTERFACE cxx_std_20)

if(SCARA_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(yaml-cpp REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)

add_subdirectory(base)
add_subdirectory(robot)
add_subdirectory(formats)
add_subdirectory(executor)
if(SCARA_BUILD_COMPILER)
  add_subdirectory(geometry)
  add_subdirectory(compiler)
endif()
add_subdirectory(tools)

if(SCARA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
