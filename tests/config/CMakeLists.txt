# Config loader tests: descriptor-only test nodes for the loader's unit tests (they land in
# their own directory, away from the broken test plugins), and `saccade check` / `saccade graph`
# end to end on the example configs of this folder.
set(_config_plugin_dir ${CMAKE_BINARY_DIR}/tests/config/plugins)
saccade_add_plugin(NAME test_config_nodes SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/nodes.c
                   OUTPUT_DIRECTORY ${_config_plugin_dir})
target_compile_options(test_config_nodes PRIVATE -Wall -Wextra)

if(TARGET saccade_core_tests)
  add_dependencies(saccade_core_tests test_config_nodes)
  target_compile_definitions(saccade_core_tests PRIVATE
    SACCADE_CONFIG_TEST_PLUGIN_DIR="${_config_plugin_dir}")
endif()

if(TARGET saccade AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/check_test.py)
  add_test(NAME config_check
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_test.py
                   $<TARGET_FILE:saccade> ${_config_plugin_dir} ${CMAKE_CURRENT_SOURCE_DIR})
endif()
