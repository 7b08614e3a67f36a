# The host: loader, registry, params, packet runtime, file codecs, and the `saccade` CLI.
file(GLOB SACCADE_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(FILTER SACCADE_CORE_SOURCES EXCLUDE REGEX "_test\\.cpp$")
add_library(saccade_core STATIC ${SACCADE_CORE_SOURCES})
add_library(Saccade::core ALIAS saccade_core)
target_include_directories(saccade_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(saccade_core
  PUBLIC Saccade::sdk Threads::Threads ${CMAKE_DL_LIBS}
  PRIVATE opencv_core opencv_imgproc opencv_imgcodecs PkgConfig::SNDFILE nlohmann_json::nlohmann_json yaml-cpp)
target_compile_definitions(saccade_core PRIVATE
  SACCADE_VERSION="${PROJECT_VERSION}"
  SACCADE_BUILD_DIR="${CMAKE_BINARY_DIR}"
  SACCADE_BUILD_PLUGIN_DIR="${SACCADE_BUILD_PLUGIN_DIR}"
  SACCADE_INSTALL_PLUGIN_DIR="${SACCADE_INSTALL_PLUGIN_DIR}")

file(GLOB SACCADE_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(saccade ${SACCADE_CLI_SOURCES})
target_link_libraries(saccade PRIVATE saccade_core CLI11::CLI11 nlohmann_json::nlohmann_json
  opencv_core opencv_imgcodecs)
if(TARGET saccade_conformance)
  target_link_libraries(saccade PRIVATE saccade_conformance)
endif()
target_compile_definitions(saccade PRIVATE SACCADE_VERSION="${PROJECT_VERSION}")
saccade_unity_build(saccade_core saccade)
install(TARGETS saccade RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

if(BUILD_TESTING)
  file(GLOB SACCADE_CORE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*_test.cpp)
  if(SACCADE_CORE_TESTS)
    add_executable(saccade_core_tests ${CMAKE_SOURCE_DIR}/tests/doctest_main.cpp ${SACCADE_CORE_TESTS})
    target_link_libraries(saccade_core_tests PRIVATE saccade_core doctest::doctest
      opencv_core opencv_imgcodecs nlohmann_json::nlohmann_json)
    target_compile_definitions(saccade_core_tests PRIVATE
      SACCADE_BUILD_PLUGIN_DIR="${SACCADE_BUILD_PLUGIN_DIR}"
      SACCADE_TEST_PLUGIN_DIR="${CMAKE_BINARY_DIR}/tests/plugins"
      SACCADE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
    saccade_unity_build(saccade_core_tests)
    add_test(NAME core COMMAND saccade_core_tests)
  endif()
endif()
