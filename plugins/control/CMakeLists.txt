# saccade_control: controllers that move sensors: active_view (on a rejected view, up to three
# pan-tilt moves elsewhere; Biron et al., gist place recognition with active vision, §3.3).
saccade_add_plugin(NAME saccade_control
  SOURCES plugin.cpp active_view.cpp)
set_property(GLOBAL APPEND PROPERTY SACCADE_FIRST_PARTY_PLUGINS saccade_control)

if(BUILD_TESTING)
  add_executable(saccade_control_tests ${CMAKE_SOURCE_DIR}/tests/doctest_main.cpp
    active_view_test.cpp)
  target_link_libraries(saccade_control_tests PRIVATE saccade_test_harness)
  # The closed-loop case steers the simulated pan-tilt camera of saccade_drivers.
  add_dependencies(saccade_control_tests saccade_control saccade_drivers)
  target_compile_definitions(saccade_control_tests PRIVATE
    SACCADE_TEST_PLUGIN="$<TARGET_FILE:saccade_control>"
    SACCADE_DRIVERS_PLUGIN="$<TARGET_FILE:saccade_drivers>"
    SACCADE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_test(NAME control COMMAND saccade_control_tests)
endif()

saccade_unity_build(saccade_control saccade_control_tests)
