# saccade_track: the people tracker (Kalman prediction, Hungarian assignment on position and
# torso colour) and the head crops of Aguirre et al. §2 and §3.1. Shares plugins/detect's
# objects_support.hpp.
saccade_add_plugin(NAME saccade_track
  SOURCES plugin.cpp people.cpp hungarian.cpp head_crop.cpp
  LIBRARIES opencv_core opencv_imgproc opencv_video)
set_property(GLOBAL APPEND PROPERTY SACCADE_FIRST_PARTY_PLUGINS saccade_track)

if(BUILD_TESTING)
  # hungarian_test.cpp tests the assignment directly, so its source is compiled in as well.
  add_executable(saccade_track_tests ${CMAKE_SOURCE_DIR}/tests/doctest_main.cpp
    hungarian.cpp hungarian_test.cpp people_test.cpp head_crop_test.cpp)
  target_link_libraries(saccade_track_tests PRIVATE saccade_test_harness opencv_imgproc)
  add_dependencies(saccade_track_tests saccade_track)
  target_compile_definitions(saccade_track_tests PRIVATE
    SACCADE_TEST_PLUGIN="$<TARGET_FILE:saccade_track>"
    SACCADE_TEST_DIR="${CMAKE_CURRENT_BINARY_DIR}/test_scratch")
  add_test(NAME track COMMAND saccade_track_tests)
endif()
