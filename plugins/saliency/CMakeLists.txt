# saccade_saliency: visual saliency nodes: spectral_residual and depth_bias (Ratajczak et al.
# 2016), center_surround and gabor_orientation (BILAS, Frintrop et al.).
saccade_add_plugin(NAME saccade_saliency
  SOURCES plugin.cpp spectral_residual.cpp depth_bias.cpp center_surround.cpp
    gabor_orientation.cpp
  LIBRARIES opencv_core opencv_imgproc)
set_property(GLOBAL APPEND PROPERTY SACCADE_FIRST_PARTY_PLUGINS saccade_saliency)

if(BUILD_TESTING)
  file(GLOB SACCADE_SALIENCY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
  if(SACCADE_SALIENCY_TESTS)
    add_executable(saccade_saliency_tests ${CMAKE_SOURCE_DIR}/tests/doctest_main.cpp
      ${SACCADE_SALIENCY_TESTS})
    target_link_libraries(saccade_saliency_tests PRIVATE saccade_test_harness
      opencv_imgproc opencv_imgcodecs opencv_videoio)
    # OpenCV contrib's spectral residual (opencv_saliency) is the peer the node is compared to.
    find_package(OpenCV QUIET COMPONENTS saliency)
    if(OpenCV_saliency_FOUND OR TARGET opencv_saliency)
      target_link_libraries(saccade_saliency_tests PRIVATE opencv_saliency)
      target_compile_definitions(saccade_saliency_tests PRIVATE SACCADE_HAVE_OPENCV_SALIENCY=1)
    endif()
    add_dependencies(saccade_saliency_tests saccade_saliency)
    target_compile_definitions(saccade_saliency_tests PRIVATE
      SACCADE_TEST_PLUGIN="$<TARGET_FILE:saccade_saliency>"
      SACCADE_SALIENCY_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
      SACCADE_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
      SACCADE_TEST_DIR="${CMAKE_CURRENT_BINARY_DIR}/test_scratch")
    add_test(NAME saliency COMMAND saccade_saliency_tests)
  endif()
endif()

saccade_unity_build(saccade_saliency saccade_saliency_tests)
