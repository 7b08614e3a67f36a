# saccade_stereo: stereo matching (OpenCV StereoSGBM / StereoBM) and reprojection of disparities
# to points in the robot frame, the front end of the people detection of Aguirre et al. §2.
find_package(OpenCV REQUIRED COMPONENTS core imgproc calib3d)
saccade_add_plugin(NAME saccade_stereo
  SOURCES plugin.cpp disparity.cpp reproject.cpp
  LIBRARIES opencv_core opencv_imgproc opencv_calib3d)
set_property(GLOBAL APPEND PROPERTY SACCADE_FIRST_PARTY_PLUGINS saccade_stereo)

if(BUILD_TESTING)
  add_executable(saccade_stereo_tests ${CMAKE_SOURCE_DIR}/tests/doctest_main.cpp
    disparity_test.cpp reproject_test.cpp)
  target_link_libraries(saccade_stereo_tests PRIVATE saccade_test_harness saccade_sim
    opencv_core opencv_imgproc opencv_calib3d)
  add_dependencies(saccade_stereo_tests saccade_stereo)
  target_compile_definitions(saccade_stereo_tests PRIVATE
    SACCADE_TEST_PLUGIN="$<TARGET_FILE:saccade_stereo>"
    SACCADE_TEST_DIR="${CMAKE_CURRENT_BINARY_DIR}/test-files"
    SACCADE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_test(NAME stereo COMMAND saccade_stereo_tests)
  set_tests_properties(stereo PROPERTIES TIMEOUT 600)
endif()

saccade_unity_build(saccade_stereo saccade_stereo_tests)
