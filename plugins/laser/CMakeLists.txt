# saccade_laser: laser scans rendered as images (range_image, reflectance_image) for the
# bimodal laser attention system of Frintrop et al. (BILAS) §3.1.
saccade_add_plugin(NAME saccade_laser
  SOURCES plugin.cpp range_image.cpp reflectance_image.cpp
  LIBRARIES opencv_core)
set_property(GLOBAL APPEND PROPERTY SACCADE_FIRST_PARTY_PLUGINS saccade_laser)

if(BUILD_TESTING)
  add_executable(saccade_laser_tests ${CMAKE_SOURCE_DIR}/tests/doctest_main.cpp
    range_image_test.cpp reflectance_image_test.cpp)
  target_link_libraries(saccade_laser_tests PRIVATE saccade_test_harness)
  add_dependencies(saccade_laser_tests saccade_laser)
  target_compile_definitions(saccade_laser_tests PRIVATE
    SACCADE_TEST_PLUGIN="$<TARGET_FILE:saccade_laser>"
    SACCADE_TEST_DIR="${CMAKE_CURRENT_BINARY_DIR}/test_scratch")
  add_test(NAME laser COMMAND saccade_laser_tests)
endif()

saccade_unity_build(saccade_laser saccade_laser_tests)
