# `saccade run` and `saccade bench` end to end on graphs of the test nodes (tests/plugins_graph):
# thread-count independence, live drops, feedback, SIGINT, node errors.
if(TARGET saccade AND TARGET test_graph)
  add_test(NAME graph_run
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/run_test.py
                   $<TARGET_FILE:saccade> ${CMAKE_BINARY_DIR}/tests/plugins_graph)
  set_tests_properties(graph_run PROPERTIES TIMEOUT 300)
endif()

# Replaces malloc for the whole process: not with the sanitizers, which provide their own.
if(TARGET test_graph AND NOT SACCADE_SANITIZE)
  add_executable(saccade_graph_alloc_test ${CMAKE_SOURCE_DIR}/tests/doctest_main.cpp
                 ${CMAKE_CURRENT_SOURCE_DIR}/alloc_test.cpp)
  target_link_libraries(saccade_graph_alloc_test PRIVATE saccade_core doctest::doctest)
  target_compile_definitions(saccade_graph_alloc_test PRIVATE
    SACCADE_GRAPH_PLUGIN_DIR="${CMAKE_BINARY_DIR}/tests/plugins_graph")
  add_dependencies(saccade_graph_alloc_test test_graph)
  add_test(NAME graph_alloc COMMAND saccade_graph_alloc_test)
endif()

# The example config under configs/examples, run as a user would, checked against OpenCV.
if(TARGET saccade AND TARGET saccade_io AND TARGET saccade_image)
  add_test(NAME example_config
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/example_config_test.py
                   $<TARGET_FILE:saccade> ${CMAKE_SOURCE_DIR})
endif()
