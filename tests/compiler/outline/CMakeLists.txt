# The outline stage: px outlines -> robot mm (no photo: outlines given in px).
add_executable(outline_tests outlines_mm_test.cpp)
target_link_libraries(outline_tests PRIVATE scara::compiler GTest::gtest_main scara_warnings)
gtest_discover_tests(outline_tests)
