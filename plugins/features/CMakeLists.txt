# saccade_features: feature extractors for classifiers (haar: Viola-Jones Haar-like features;
# gist: holistic scene features for place recognition).
saccade_add_plugin(NAME saccade_features
  SOURCES plugin.cpp adaboost_used.cpp haar.cpp haar_features.cpp gist.cpp gist_features.cpp
  LIBRARIES opencv_core opencv_imgproc)
set_property(GLOBAL APPEND PROPERTY SACCADE_FIRST_PARTY_PLUGINS saccade_features)

if(BUILD_TESTING)
  add_executable(saccade_features_tests ${CMAKE_SOURCE_DIR}/tests/doctest_main.cpp
    haar_test.cpp haar_features.cpp gist_test.cpp gist_features.cpp)
  target_link_libraries(saccade_features_tests PRIVATE saccade_test_harness opencv_core
    opencv_imgproc)
  add_dependencies(saccade_features_tests saccade_features)
  target_compile_definitions(saccade_features_tests PRIVATE
    SACCADE_TEST_PLUGIN="$<TARGET_FILE:saccade_features>"
    SACCADE_TEST_DIR="${CMAKE_CURRENT_BINARY_DIR}/test_scratch"
    SACCADE_GIST_REFERENCE="${CMAKE_CURRENT_SOURCE_DIR}/gist_reference.py")
  add_test(NAME features COMMAND saccade_features_tests)
endif()

saccade_unity_build(saccade_features saccade_features_tests)
