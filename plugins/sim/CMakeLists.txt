# saccade_sim: the scene simulator as a static library (scene model and loader, ray-cast cameras
# and laser, microphones, truth), linked into the driver plugins' `sim` backends. Not a plugin
# itself. Sources: src/*.cpp; unit tests: src/*_test.cpp; benchmark: bench/sim_bench.cpp.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d objdetect)
pkg_check_modules(SAMPLERATE REQUIRED IMPORTED_TARGET samplerate)

file(GLOB _sim_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(FILTER _sim_sources EXCLUDE REGEX "_test\\.cpp$")
add_library(saccade_sim STATIC ${_sim_sources})
set_target_properties(saccade_sim PROPERTIES POSITION_INDEPENDENT_CODE ON)
if(SACCADE_SANITIZE)
  target_compile_options(saccade_sim PRIVATE -O1)  # see the top-level CMakeLists.txt
endif()
target_include_directories(saccade_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(saccade_sim PUBLIC Eigen3::Eigen opencv_core opencv_imgproc opencv_imgcodecs
  PRIVATE yaml-cpp nlohmann_json::nlohmann_json PkgConfig::SNDFILE PkgConfig::SAMPLERATE)
# Public so that users of truth.hpp get nlohmann's forward declarations.
target_link_libraries(saccade_sim PUBLIC nlohmann_json::nlohmann_json)

if(BUILD_TESTING)
  file(GLOB _sim_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*_test.cpp)
  add_executable(saccade_sim_tests ${CMAKE_SOURCE_DIR}/tests/doctest_main.cpp ${_sim_tests})
  target_link_libraries(saccade_sim_tests PRIVATE saccade_sim doctest::doctest opencv_calib3d opencv_objdetect
    PkgConfig::SNDFILE)
  target_compile_definitions(saccade_sim_tests PRIVATE
    SACCADE_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    SACCADE_SIM_TEST_DIR="${CMAKE_CURRENT_BINARY_DIR}/test-files")
  add_test(NAME sim COMMAND saccade_sim_tests)
  set_tests_properties(sim PROPERTIES TIMEOUT 600)
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/sim_bench.cpp)
  add_executable(saccade_sim_bench ${CMAKE_CURRENT_SOURCE_DIR}/bench/sim_bench.cpp)
  target_link_libraries(saccade_sim_bench PRIVATE saccade_sim)
  target_compile_definitions(saccade_sim_bench PRIVATE SACCADE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_custom_target(bench_sim COMMAND saccade_sim_bench DEPENDS saccade_sim_bench USES_TERMINAL
    COMMENT "Simulator: rendering time per frame for each sensor")
endif()

saccade_unity_build(saccade_sim saccade_sim_tests)
# truth.cpp and its test keep names of their own (kPi, kNear) that other files also define.
set_source_files_properties(src/truth.cpp src/truth_test.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
