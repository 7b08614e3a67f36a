# `saccade node` end to end: runs first-party image nodes on generated files and checks the
# outputs against OpenCV/numpy computed independently by /usr/bin/python3.
if(TARGET saccade AND TARGET saccade_image)
  add_test(NAME cli_node
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli_node_test.py
                   $<TARGET_FILE:saccade> ${SACCADE_BUILD_PLUGIN_DIR})
  set_tests_properties(cli_node PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
endif()
