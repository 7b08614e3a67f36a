# Small plain-C plugin libraries for the loader, registry and CLI tests: one valid two-node
# library and one library per way of being refused. They land in tests/plugins of the build
# tree (SACCADE_TEST_PLUGIN_DIR), away from the first-party plugin directory.
set(_test_plugin_dir ${CMAKE_BINARY_DIR}/tests/plugins)
set(_test_plugins)
foreach(name valid abi2 abi_newer_minor init_fails no_factory bad_descriptor dup_a dup_b dup_inside)
  saccade_add_plugin(NAME test_${name} SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/${name}.c
                     OUTPUT_DIRECTORY ${_test_plugin_dir})
  target_compile_options(test_${name} PRIVATE -Wall -Wextra)
  list(APPEND _test_plugins test_${name})
endforeach()

# Not a plugin at all (no entry symbol), so it cannot use the plugin version script.
add_library(test_no_entry MODULE ${CMAKE_CURRENT_SOURCE_DIR}/no_entry.c)
set_target_properties(test_no_entry PROPERTIES PREFIX "lib" LIBRARY_OUTPUT_DIRECTORY ${_test_plugin_dir})
list(APPEND _test_plugins test_no_entry)

if(TARGET saccade_core_tests)
  add_dependencies(saccade_core_tests ${_test_plugins})
endif()

# The `saccade plugins` and `saccade inspect` verbs, end to end on the test libraries.
if(TARGET saccade AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.py)
  add_test(NAME cli_plugins_inspect
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.py
                   $<TARGET_FILE:saccade> ${_test_plugin_dir})
endif()
