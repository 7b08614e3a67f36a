# saccade_detect: detectors applied to given regions: the Haar cascade face confirmation of
# Aguirre et al. §2 (cascade).
saccade_add_plugin(NAME saccade_detect
  SOURCES plugin.cpp cascade.cpp
  LIBRARIES opencv_core opencv_imgproc opencv_objdetect)
set_property(GLOBAL APPEND PROPERTY SACCADE_FIRST_PARTY_PLUGINS saccade_detect)

if(BUILD_TESTING)
  # The simulator renders the faces of the tests (plugins/sim; its test helpers build scenes in
  # code).
  add_executable(saccade_detect_tests ${CMAKE_SOURCE_DIR}/tests/doctest_main.cpp
    cascade_test.cpp)
  target_include_directories(saccade_detect_tests PRIVATE ${CMAKE_SOURCE_DIR}/plugins/sim/src)
  target_link_libraries(saccade_detect_tests PRIVATE saccade_test_harness saccade_sim
    opencv_imgproc opencv_objdetect)
  add_dependencies(saccade_detect_tests saccade_detect)
  target_compile_definitions(saccade_detect_tests PRIVATE
    SACCADE_TEST_PLUGIN="$<TARGET_FILE:saccade_detect>"
    SACCADE_TEST_DIR="${CMAKE_CURRENT_BINARY_DIR}/test_scratch")
  add_test(NAME detect COMMAND saccade_detect_tests)
endif()

saccade_unity_build(saccade_detect saccade_detect_tests)
