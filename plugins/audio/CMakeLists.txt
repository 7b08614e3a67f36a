# saccade_audio: first-party audio nodes (butterworth, energy_gate, itd_localizer).
set(SACCADE_AUDIO_NODES butterworth energy_gate itd_localizer)
set(_audio_sources plugin.cpp butterworth_design.cpp)
foreach(node ${SACCADE_AUDIO_NODES})
  list(APPEND _audio_sources ${node}.cpp)
endforeach()
saccade_add_plugin(NAME saccade_audio SOURCES ${_audio_sources} LIBRARIES opencv_core)
set_property(GLOBAL APPEND PROPERTY SACCADE_FIRST_PARTY_PLUGINS saccade_audio)

if(BUILD_TESTING)
  set(_audio_tests "")
  foreach(node ${SACCADE_AUDIO_NODES})
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${node}_test.cpp)
      list(APPEND _audio_tests ${node}_test.cpp)
    endif()
  endforeach()
  # The design code is compiled into the tests too, to compare it with scipy directly.
  add_executable(saccade_audio_tests ${CMAKE_SOURCE_DIR}/tests/doctest_main.cpp
    butterworth_design.cpp ${_audio_tests})
  target_link_libraries(saccade_audio_tests PRIVATE saccade_test_harness)
  add_dependencies(saccade_audio_tests saccade_audio)
  target_compile_definitions(saccade_audio_tests PRIVATE
    SACCADE_TEST_PLUGIN="$<TARGET_FILE:saccade_audio>"
    SACCADE_TEST_DIR="${CMAKE_CURRENT_BINARY_DIR}/test-files")
  add_test(NAME audio COMMAND saccade_audio_tests)
endif()

saccade_unity_build(saccade_audio saccade_audio_tests)
