# saccade_fusion: map fusion nodes (product, weighted_sum) of Ratajczak et al. 2016 §III.E.
saccade_add_plugin(NAME saccade_fusion
  SOURCES plugin.cpp product.cpp weighted_sum.cpp
  LIBRARIES opencv_core opencv_imgproc)
set_property(GLOBAL APPEND PROPERTY SACCADE_FIRST_PARTY_PLUGINS saccade_fusion)

if(BUILD_TESTING)
  add_executable(saccade_fusion_tests ${CMAKE_SOURCE_DIR}/tests/doctest_main.cpp
    product_test.cpp weighted_sum_test.cpp)
  target_link_libraries(saccade_fusion_tests PRIVATE saccade_test_harness opencv_imgproc)
  add_dependencies(saccade_fusion_tests saccade_fusion)
  target_compile_definitions(saccade_fusion_tests PRIVATE
    SACCADE_TEST_PLUGIN="$<TARGET_FILE:saccade_fusion>")
  add_test(NAME fusion COMMAND saccade_fusion_tests)
endif()
