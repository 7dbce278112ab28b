# Vision tests (in folders as compiler/vision), the synthetic-photo kit, the sample-photo writer and the
# accuracy benchmark.
# The kit writes its photos with OpenCV's codecs (JPEG at a chosen quality); the product has
# only a reader and a PNG writer, and never links imgcodecs.
find_package(OpenCV 4 REQUIRED COMPONENTS imgcodecs)
add_library(scara_vision_testkit STATIC synthetic_photo.cpp shape_classes.cpp real_photos.cpp)
target_include_directories(scara_vision_testkit PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(scara_vision_testkit PUBLIC scara::compiler opencv_imgcodecs PRIVATE yaml-cpp scara_warnings)

add_executable(vision_tests
  photo/photo_file_test.cpp
  mask/mask_modes_test.cpp
  mask/region_equivalence_test.cpp
  mask/disc_morphology_test.cpp
  mask/mid_level_mask_test.cpp
  edges/spikes_and_slots_test.cpp
  corners/corners_test.cpp
  corners/wedge_fit_test.cpp
  checks/outline_vs_mask_test.cpp
  checks/outline_vs_photo_test.cpp
  checks/threshold_check_test.cpp
  strokes/skeleton_graph_test.cpp
  strokes/strokes_test.cpp
  end_to_end_test.cpp
  outlines_test.cpp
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

add_executable(fillet_fit_bench corners/fillet_fit_bench.cpp)
target_link_libraries(fillet_fit_bench PRIVATE scara_vision_testkit scara_warnings)

add_executable(vision_work_bench vision_work_bench.cpp)
target_link_libraries(vision_work_bench PRIVATE scara::compiler scara_warnings)
target_compile_definitions(vision_work_bench PRIVATE SCARA_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/samples")

add_executable(vision_accuracy_bench vision_accuracy_bench.cpp)
target_link_libraries(vision_accuracy_bench PRIVATE scara_vision_testkit scara_warnings)
target_compile_definitions(vision_accuracy_bench PRIVATE SCARA_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/samples")

add_executable(vision_growth_bench vision_growth_bench.cpp)
target_link_libraries(vision_growth_bench PRIVATE scara_vision_testkit scara_warnings)

add_executable(real_photo_bench real_photo_bench.cpp)
target_link_libraries(real_photo_bench PRIVATE scara_vision_testkit scara_warnings)
target_compile_definitions(real_photo_bench PRIVATE SCARA_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/samples")

# The vision failure header stands without OpenCV (an exit-code table may include it): this
# object library sees the repository's headers and no OpenCV include path.
add_library(vision_failure_header_check OBJECT vision_failure_header_check.cpp)
target_include_directories(vision_failure_header_check PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(vision_failure_header_check PRIVATE scara_warnings)
