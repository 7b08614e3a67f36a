# saccade_filter: temporal filters: smooth (over tracked objects, keyed by object id: the
# exponential smoothing of the head pose of Aguirre et al. §3.1, Eq. 1); majority_vote (a
# per-frame label voted over several frame windows: the gist place recognition paper §3.2).
saccade_add_plugin(NAME saccade_filter
  SOURCES plugin.cpp smooth.cpp majority_vote.cpp)
set_property(GLOBAL APPEND PROPERTY SACCADE_FIRST_PARTY_PLUGINS saccade_filter)

if(BUILD_TESTING)
  add_executable(saccade_filter_tests ${CMAKE_SOURCE_DIR}/tests/doctest_main.cpp
    smooth_test.cpp majority_vote_test.cpp)
  target_link_libraries(saccade_filter_tests PRIVATE saccade_test_harness)
  add_dependencies(saccade_filter_tests saccade_filter)
  target_compile_definitions(saccade_filter_tests PRIVATE
    SACCADE_TEST_PLUGIN="$<TARGET_FILE:saccade_filter>")
  add_test(NAME filter COMMAND saccade_filter_tests)
endif()

saccade_unity_build(saccade_filter saccade_filter_tests)
