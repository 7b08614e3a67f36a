# A host embedded in an application: builds a graph in code or loads a config, runs it and
# receives packets through callbacks. Its tests need the runner's test nodes and the image
# plugins.
add_executable(embed_host main.cpp)
target_link_libraries(embed_host PRIVATE Saccade::core)

# tests/plugins_graph is configured after examples/, so its target cannot be tested for here.
if(BUILD_TESTING AND TARGET saccade_image)
  set(_graph_plugins ${CMAKE_BINARY_DIR}/tests/plugins_graph)
  add_test(NAME example.embed_host
           COMMAND embed_host --plugin-path ${_graph_plugins} --plugin-path ${SACCADE_BUILD_PLUGIN_DIR})
  set_tests_properties(example.embed_host PROPERTIES PASS_REGULAR_EXPRESSION "frames: 200, white masks: 99\n")
  add_test(NAME example.embed_host_config
           COMMAND embed_host --plugin-path ${_graph_plugins} ${CMAKE_CURRENT_SOURCE_DIR}/graph.yaml double.out)
  set_tests_properties(example.embed_host_config PROPERTIES PASS_REGULAR_EXPRESSION
    "saccade.vector at 0 ns: 0\nsaccade.vector at 100000000 ns: 2\nsaccade.vector at 200000000 ns: 4\n")
endif()
