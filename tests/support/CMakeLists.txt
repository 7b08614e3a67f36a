# saccade_test_harness: the shared header of the plugin tests (saccade/test/harness.hpp).
# Each plugin folder's test target links it and defines SACCADE_TEST_PLUGIN (its plugin
# library) and, when its tests write files, SACCADE_TEST_DIR (their scratch root).
add_library(saccade_test_harness INTERFACE)
target_include_directories(saccade_test_harness INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(saccade_test_harness INTERFACE saccade_core doctest::doctest opencv_core)
