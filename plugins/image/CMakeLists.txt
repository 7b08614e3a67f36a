# saccade_image: first-party image nodes (convert, resize, temporal_blend, normalize, threshold).
saccade_add_plugin(NAME saccade_image
  SOURCES plugin.cpp convert.cpp resize.cpp temporal_blend.cpp normalize.cpp threshold.cpp
  LIBRARIES opencv_core opencv_imgproc)
set_property(GLOBAL APPEND PROPERTY SACCADE_FIRST_PARTY_PLUGINS saccade_image)

if(BUILD_TESTING)
  file(GLOB SACCADE_IMAGE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
  if(SACCADE_IMAGE_TESTS)
    add_executable(saccade_image_tests ${CMAKE_SOURCE_DIR}/tests/doctest_main.cpp
      ${SACCADE_IMAGE_TESTS})
    target_link_libraries(saccade_image_tests PRIVATE saccade_test_harness opencv_imgproc)
    # A test-only library exercising plugin.hpp; kept out of the plugin directory.
    saccade_add_plugin(NAME saccade_sdk_probe SOURCES plugin_hpp_probe.cpp
      OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    add_dependencies(saccade_image_tests saccade_image saccade_sdk_probe)
    target_compile_definitions(saccade_image_tests PRIVATE
      SACCADE_TEST_PLUGIN="$<TARGET_FILE:saccade_image>"
      SACCADE_SDK_PROBE_PLUGIN="$<TARGET_FILE:saccade_sdk_probe>")
    add_test(NAME image COMMAND saccade_image_tests)
  endif()
endif()

saccade_unity_build(saccade_image saccade_image_tests)
