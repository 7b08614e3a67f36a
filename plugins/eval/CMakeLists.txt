# saccade_eval: evaluation nodes usable in any graph (box_overlap: area precision/recall/F).
saccade_add_plugin(NAME saccade_eval
  SOURCES plugin.cpp box_overlap.cpp
  LIBRARIES nlohmann_json::nlohmann_json)
set_property(GLOBAL APPEND PROPERTY SACCADE_FIRST_PARTY_PLUGINS saccade_eval)

if(BUILD_TESTING)
  add_executable(saccade_eval_tests ${CMAKE_SOURCE_DIR}/tests/doctest_main.cpp
    box_overlap_test.cpp)
  target_link_libraries(saccade_eval_tests PRIVATE saccade_test_harness
    nlohmann_json::nlohmann_json)
  add_dependencies(saccade_eval_tests saccade_eval)
  target_compile_definitions(saccade_eval_tests PRIVATE
    SACCADE_TEST_PLUGIN="$<TARGET_FILE:saccade_eval>"
    SACCADE_TEST_DIR="${CMAKE_CURRENT_BINARY_DIR}/test-files")
  add_test(NAME eval COMMAND saccade_eval_tests)
endif()

saccade_unity_build(saccade_eval saccade_eval_tests)
