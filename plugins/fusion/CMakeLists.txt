# saccade_fusion: map fusion nodes: product and weighted_sum (Ratajczak et al. 2016 §III.E),
# uniqueness (BILAS's w() and n(0, m), Frintrop et al. 2005 §4.2) and itti_normalize (Itti's N()).
saccade_add_plugin(NAME saccade_fusion
  SOURCES plugin.cpp product.cpp weighted_sum.cpp uniqueness.cpp itti_normalize.cpp
  LIBRARIES opencv_core opencv_imgproc)
set_property(GLOBAL APPEND PROPERTY SACCADE_FIRST_PARTY_PLUGINS saccade_fusion)

if(BUILD_TESTING)
  add_executable(saccade_fusion_tests ${CMAKE_SOURCE_DIR}/tests/doctest_main.cpp
    product_test.cpp weighted_sum_test.cpp uniqueness_test.cpp itti_normalize_test.cpp)
  target_link_libraries(saccade_fusion_tests PRIVATE saccade_test_harness opencv_imgproc)
  add_dependencies(saccade_fusion_tests saccade_fusion)
  target_compile_definitions(saccade_fusion_tests PRIVATE
    SACCADE_TEST_PLUGIN="$<TARGET_FILE:saccade_fusion>"
    SACCADE_TEST_DIR="${CMAKE_CURRENT_BINARY_DIR}/test_scratch")
  add_test(NAME fusion COMMAND saccade_fusion_tests)
endif()

saccade_unity_build(saccade_fusion saccade_fusion_tests)
