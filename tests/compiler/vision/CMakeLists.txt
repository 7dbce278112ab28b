# Vision and calibration tests, the synthetic-photo kit, the sample-photo writer and the
# accuracy benchmark.
# The kit writes its photos with OpenCV's codecs (JPEG at a chosen quality); the product has
# only a reader and a PNG writer, and never links imgcodecs.
find_package(OpenCV 4 REQUIRED COMPONENTS imgcodecs)
add_library(scara_vision_testkit STATIC synthetic_photo.cpp shape_classes.cpp real_photos.cpp)
target_include_directories(scara_vision_testkit PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(scara_vision_testkit PUBLIC scara::compiler opencv_imgcodecs PRIVATE yaml-cpp scara_warnings)

add_executable(vision_tests
  calibration_fit_test.cpp
  calibration_files_test.cpp
  corners_test.cpp
  lost_features_test.cpp
  missed_features_test.cpp
  wedge_fit_test.cpp
  end_to_end_test.cpp
  mask_modes_test.cpp
  outlines_test.cpp
  photo_file_test.cpp
  region_equivalence_test.cpp
  skeleton_graph_test.cpp
  thin_features_test.cpp
  threshold_warnings_test.cpp
  vision_options_test.cpp
  work_budget_test.cpp
  tone_curve_test.cpp
  real_photos_test.cpp)
target_link_libraries(vision_tests PRIVATE scara_vision_testkit GTest::gtest_main scara_warnings)
target_compile_definitions(vision_tests PRIVATE
  SCARA_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/samples"
  SCARA_CALIB_EXE="$<TARGET_FILE:scara-calib>")
add_dependencies(vision_tests scara-calib)
gtest_discover_tests(vision_tests)

# Writes samples/photos/*.png, their truth CSVs and samples/calib/*.yaml:
#   scara-make-sample-photos SAMPLES_DIR
add_executable(scara-make-sample-photos make_sample_photos_main.cpp)
target_link_libraries(scara-make-sample-photos PRIVATE scara_vision_testkit scara_warnings)

add_executable(fillet_fit_bench fillet_fit_bench.cpp)
target_link_libraries(fillet_fit_bench PRIVATE scara_vision_testkit scara_warnings)

add_executable(vision_work_bench vision_work_bench.cpp)
target_link_libraries(vision_work_bench PRIVATE scara::compiler scara_warnings)
target_compile_definitions(vision_work_bench PRIVATE SCARA_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/samples")

add_executable(vision_accuracy_bench vision_accuracy_bench.cpp)
target_link_libraries(vision_accuracy_bench PRIVATE scara_vision_testkit scara_warnings)
target_compile_definitions(vision_accuracy_bench PRIVATE SCARA_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/samples")

# The calibration readers alone (no CGAL, no vision): plane calibration, camera model, point CSV.
find_package(OpenCV 4 REQUIRED COMPONENTS core calib3d)
foreach(reader calibration_yaml camera_yaml point_csv)
  scara_add_fuzzer(${reader}_fuzz SOURCES ${reader}_fuzz.cpp
    ${PROJECT_SOURCE_DIR}/compiler/calibration/calibration_files.cpp
    ${PROJECT_SOURCE_DIR}/compiler/calibration/calibration_fit.cpp
    ${PROJECT_SOURCE_DIR}/compiler/camera/plane_mapping.cpp
    ${PROJECT_SOURCE_DIR}/compiler/camera/lens.cpp
    ${PROJECT_SOURCE_DIR}/compiler/calibration/point_pairs_csv.cpp
    ${PROJECT_SOURCE_DIR}/compiler/camera/tone_curve.cpp
    LIBRARIES scara::formats scara::robot yaml-cpp ${OpenCV_LIBS})
  if(TARGET ${reader}_fuzz)
    target_include_directories(${reader}_fuzz PRIVATE ${PROJECT_SOURCE_DIR})
  endif()
endforeach()

add_executable(real_photo_bench real_photo_bench.cpp)
target_link_libraries(real_photo_bench PRIVATE scara_vision_testkit scara_warnings)
target_compile_definitions(real_photo_bench PRIVATE SCARA_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/samples")
