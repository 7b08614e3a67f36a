# The state and train extensions: a trainable test plugin (nearest centroid), the host's calls
# into it (train_test.cpp) and `saccade train` end to end against scikit-learn (train_cli_test.py).
set(_train_plugin_dir ${CMAKE_BINARY_DIR}/tests/train/plugins)
saccade_add_plugin(NAME test_train SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/train_plugin.cpp
                   OUTPUT_DIRECTORY ${_train_plugin_dir})

add_executable(saccade_train_tests ${CMAKE_SOURCE_DIR}/tests/doctest_main.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/train_test.cpp)
target_link_libraries(saccade_train_tests PRIVATE saccade_core doctest::doctest)
add_dependencies(saccade_train_tests test_train)
target_compile_definitions(saccade_train_tests PRIVATE
  SACCADE_TRAIN_TEST_PLUGIN="$<TARGET_FILE:test_train>")
add_test(NAME train COMMAND saccade_train_tests)

if(TARGET saccade)
  add_test(NAME cli_train
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/train_cli_test.py
                   $<TARGET_FILE:saccade> ${_train_plugin_dir})
  set_tests_properties(cli_train PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
endif()

# The validator on the trainable node: extensions.state_train trains, saves and reloads it.
if(TARGET saccade)
  add_test(NAME validate.test_train COMMAND saccade validate $<TARGET_FILE:test_train>)
endif()
