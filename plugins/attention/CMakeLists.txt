# saccade_attention: attention boxes and the presence decision of Ratajczak et al. 2016 §III.F;
# foci of attention with inhibition of return (foa) of Frintrop et al. 2005 §4.3.
saccade_add_plugin(NAME saccade_attention
  SOURCES plugin.cpp boxes.cpp presence.cpp foa.cpp
  LIBRARIES opencv_core opencv_imgproc)
set_property(GLOBAL APPEND PROPERTY SACCADE_FIRST_PARTY_PLUGINS saccade_attention)

if(BUILD_TESTING)
  add_executable(saccade_attention_tests ${CMAKE_SOURCE_DIR}/tests/doctest_main.cpp
    boxes_test.cpp presence_test.cpp foa_test.cpp)
  target_link_libraries(saccade_attention_tests PRIVATE saccade_test_harness opencv_imgproc)
  add_dependencies(saccade_attention_tests saccade_attention)
  target_compile_definitions(saccade_attention_tests PRIVATE
    SACCADE_TEST_PLUGIN="$<TARGET_FILE:saccade_attention>")
  add_test(NAME attention COMMAND saccade_attention_tests)
endif()

saccade_unity_build(saccade_attention saccade_attention_tests)
