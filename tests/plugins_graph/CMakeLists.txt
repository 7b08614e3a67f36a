# Test nodes for the graph runner (libtest_graph.so): sources, filters and sinks with the
# behaviours the scheduler tests need. Built into tests/plugins_graph of the build tree.
saccade_add_plugin(NAME test_graph SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/graph_nodes.cpp
                   OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests/plugins_graph)
target_compile_options(test_graph PRIVATE -Wall -Wextra)
if(TARGET saccade_core_tests)
  add_dependencies(saccade_core_tests test_graph)
endif()
