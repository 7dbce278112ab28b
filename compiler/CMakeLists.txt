# scara::compiler: the stages photo -> program, and the CLIs scara-cc, scara-calib, scara-prog, scara-verify.
# Each stage's sources are listed in its own .cmake file beside this one.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc calib3d)
# Photos are decoded by the image libraries themselves (compiler/vision/photo_file*), not by
# OpenCV's imgcodecs, whose Debian build loads GDAL, GDCM and HDF5 at every start.
find_package(JPEG REQUIRED)
find_package(PNG REQUIRED)
find_package(TIFF REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(WEBP REQUIRED IMPORTED_TARGET libwebp)

add_library(scara_compiler STATIC generator.cpp)
add_library(scara::compiler ALIAS scara_compiler)
target_include_directories(scara_compiler PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(scara_compiler PRIVATE SCARA_VERSION="${PROJECT_VERSION}")
target_link_libraries(scara_compiler
  PUBLIC scara::formats scara::robot scara::geometry ${OpenCV_LIBS}
  PRIVATE scara_warnings JPEG::JPEG PNG::PNG TIFF::TIFF PkgConfig::WEBP)

include(${CMAKE_CURRENT_SOURCE_DIR}/camera.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/vision.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/calibration.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/outline.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/planning.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/cli.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/verify.cmake)
