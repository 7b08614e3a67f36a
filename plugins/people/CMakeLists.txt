# saccade_people: plan-view occupancy and height maps of robot-frame points and the human-like
# objects found on them, the people detection of Aguirre et al. §2.
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
saccade_add_plugin(NAME saccade_people
  SOURCES plugin.cpp plan_view.cpp candidates.cpp
  LIBRARIES opencv_core opencv_imgproc)
set_property(GLOBAL APPEND PROPERTY SACCADE_FIRST_PARTY_PLUGINS saccade_people)

if(BUILD_TESTING)
  # pipeline_test.cpp runs the Bumblebee's sim backend (saccade_drivers) and saccade_stereo
  # in front of these nodes.
  add_executable(saccade_people_tests ${CMAKE_SOURCE_DIR}/tests/doctest_main.cpp
    plan_view_test.cpp candidates_test.cpp pipeline_test.cpp)
  target_link_libraries(saccade_people_tests PRIVATE saccade_test_harness opencv_core
    opencv_imgproc nlohmann_json::nlohmann_json)
  add_dependencies(saccade_people_tests saccade_people saccade_stereo saccade_drivers)
  target_compile_definitions(saccade_people_tests PRIVATE
    SACCADE_TEST_PLUGIN="$<TARGET_FILE:saccade_people>"
    SACCADE_STEREO_PLUGIN="$<TARGET_FILE:saccade_stereo>"
    SACCADE_DRIVERS_PLUGIN="$<TARGET_FILE:saccade_drivers>"
    SACCADE_TEST_DIR="${CMAKE_CURRENT_BINARY_DIR}/test-files"
    SACCADE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_test(NAME people COMMAND saccade_people_tests)
  set_tests_properties(people PROPERTIES TIMEOUT 900)
endif()

saccade_unity_build(saccade_people_tests)
