# The pure-C example plugin (org.example.c.invert), built in tree like a first-party plugin so
# that the host finds it in the build tree. Out of tree the same two lines work after
# find_package(Saccade) in a `project(... C)`.
saccade_add_plugin(NAME saccade_example_c SOURCES invert.c)
set_target_properties(saccade_example_c PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${SACCADE_BUILD_PLUGIN_DIR}
  C_STANDARD 99
  C_STANDARD_REQUIRED ON
  C_EXTENSIONS OFF)
# Strict C99 keeps the example honest: it must build with any C99 compiler.
target_compile_options(saccade_example_c PRIVATE -Wall -Wextra -pedantic -Werror)

if(BUILD_TESTING)
  # Conformance is checked with every other plugin (validate.saccade_example_c, tests/conformance).
  # Behaviour, against an independent oracle (numpy: 255 - x, and the clamped range).
  add_test(NAME example.c_plugin.invert
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/invert_test.sh
                   $<TARGET_FILE:saccade> ${SACCADE_BUILD_PLUGIN_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/invert_test)
endif()
