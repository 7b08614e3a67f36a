# saccade_motion: frame-difference motion nodes (mean_abs_diff, coarse_blobs). coarse_blobs
# shares the masked area downsampling header of plugins/saliency.
saccade_add_plugin(NAME saccade_motion
  SOURCES plugin.cpp mean_abs_diff.cpp coarse_blobs.cpp
  LIBRARIES opencv_core opencv_imgproc)
set_property(GLOBAL APPEND PROPERTY SACCADE_FIRST_PARTY_PLUGINS saccade_motion)

if(BUILD_TESTING)
  file(GLOB SACCADE_MOTION_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
  if(SACCADE_MOTION_TESTS)
    add_executable(saccade_motion_tests ${CMAKE_SOURCE_DIR}/tests/doctest_main.cpp
      ${SACCADE_MOTION_TESTS})
    target_link_libraries(saccade_motion_tests PRIVATE saccade_test_harness opencv_imgproc)
    add_dependencies(saccade_motion_tests saccade_motion)
    target_compile_definitions(saccade_motion_tests PRIVATE
      SACCADE_TEST_PLUGIN="$<TARGET_FILE:saccade_motion>"
      SACCADE_MOTION_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
    add_test(NAME motion COMMAND saccade_motion_tests)
  endif()
endif()

saccade_unity_build(saccade_motion saccade_motion_tests)
