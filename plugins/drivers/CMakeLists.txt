# saccade_drivers: the sensor drivers (Xtion, Bumblebee, SICK 3D scanner, pan-tilt camera), each
# with a `sim` backend (the scene simulator, saccade_sim, linked statically) and a `file`
# backend (recordings: videos, image folders, 16-bit depth PNGs, WAV, PCD, JSON lines). The
# SICK's PCD files are read by a small reader in sick3d.cpp rather than PCL, to keep PCL's
# headers and its VTK dependency out of this library (saccade_io_pcl holds the PCL nodes).
# The `device` backends: device/ holds the transports and wire protocols (saccade_device, no
# simulator code), emulate/ the protocol emulators (`saccade-emulate`, run by `saccade emulate`)
# that the device backends are tested against; OpenNI2, libdc1394 and ALSA are the library-backed
# devices.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio calib3d)
pkg_check_modules(OPENNI2 REQUIRED IMPORTED_TARGET libopenni2)
pkg_check_modules(DC1394 REQUIRED IMPORTED_TARGET libdc1394-2)
pkg_check_modules(ALSA REQUIRED IMPORTED_TARGET alsa)
set(_device_libraries PkgConfig::OPENNI2 PkgConfig::DC1394 PkgConfig::ALSA)

file(GLOB _device_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/device/*.cpp)
list(FILTER _device_sources EXCLUDE REGEX "_test\\.cpp$")
if(_device_sources)
  add_library(saccade_device STATIC ${_device_sources})
  set_target_properties(saccade_device PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_link_libraries(saccade_device PUBLIC Saccade::sdk Threads::Threads ${_device_libraries}
    opencv_core opencv_imgproc opencv_calib3d)
  list(APPEND _device_libraries saccade_device)
endif()

set(SACCADE_DRIVER_NODES xtion bumblebee sick3d pantilt)
set(_driver_sources plugin.cpp)
foreach(node ${SACCADE_DRIVER_NODES})
  list(APPEND _driver_sources ${node}.cpp)
endforeach()
saccade_add_plugin(NAME saccade_drivers SOURCES ${_driver_sources}
  LIBRARIES saccade_sim opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio
    opencv_calib3d PkgConfig::SNDFILE nlohmann_json::nlohmann_json ${_device_libraries})
set_property(GLOBAL APPEND PROPERTY SACCADE_FIRST_PARTY_PLUGINS saccade_drivers)

file(GLOB _emulate_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/emulate/*.cpp)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/emulate/main.cpp)
  add_executable(saccade-emulate ${_emulate_sources})
  target_link_libraries(saccade-emulate PRIVATE saccade_sim ${_device_libraries} CLI11::CLI11
    opencv_core opencv_imgproc opencv_imgcodecs nlohmann_json::nlohmann_json)
  # The host's option checks (saccade/host/cli_checks.hpp, header only), shared with `saccade`.
  target_include_directories(saccade-emulate PRIVATE ${PROJECT_SOURCE_DIR}/core/include)
  install(TARGETS saccade-emulate RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

if(BUILD_TESTING AND TARGET saccade-emulate)
  # Emulator flags that do not apply to the protocol asked for are refused, naming the flag.
  function(_saccade_emulate_refused name message)
    add_test(NAME ${name} COMMAND saccade-emulate ${ARGN})
    set_tests_properties(${name} PROPERTIES PASS_REGULAR_EXPRESSION "${message}"
                         FAIL_REGULAR_EXPRESSION "listening on")
  endfunction()
  _saccade_emulate_refused(emulate.cola_refuses_corrupt_crc
      "--corrupt-crc does not apply to --protocol cola"
      sick --protocol cola --corrupt-crc 0.1 --scene ${CMAKE_SOURCE_DIR}/configs/scenes/office_corridor.yaml)
  _saccade_emulate_refused(emulate.visca_refuses_resolution
      "--resolution does not apply to --protocol visca"
      ptu --protocol visca --resolution 100)
endif()

if(BUILD_TESTING)
  file(GLOB _driver_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
  file(GLOB _device_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/device/*_test.cpp)
  add_executable(saccade_drivers_tests ${CMAKE_SOURCE_DIR}/tests/doctest_main.cpp ${_driver_tests}
    ${_device_tests})
  target_link_libraries(saccade_drivers_tests PRIVATE saccade_test_harness saccade_sim
    opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio opencv_calib3d PkgConfig::SNDFILE
    nlohmann_json::nlohmann_json ${_device_libraries})
  # The device tests are written with their own file-local names; not batched into unity files.
  if(_device_tests)
    set_source_files_properties(${_device_tests} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
  endif()
  if(TARGET saccade-emulate)
    add_dependencies(saccade_drivers_tests saccade-emulate)
    target_compile_definitions(saccade_drivers_tests PRIVATE
      SACCADE_EMULATOR="$<TARGET_FILE:saccade-emulate>")
  endif()
  # The round trip runs `saccade run` with the file writers of saccade_io (and saccade_io_pcl,
  # defined after this folder: checked once every folder is read).
  add_dependencies(saccade_drivers_tests saccade_drivers saccade saccade_io)
  function(_saccade_drivers_tests_pcl)
    if(TARGET saccade_io_pcl)
      add_dependencies(saccade_drivers_tests saccade_io_pcl)
    endif()
  endfunction()
  cmake_language(DEFER DIRECTORY ${CMAKE_SOURCE_DIR} CALL _saccade_drivers_tests_pcl)
  target_compile_definitions(saccade_drivers_tests PRIVATE
    SACCADE_TEST_PLUGIN="$<TARGET_FILE:saccade_drivers>"
    SACCADE_TEST_DIR="${CMAKE_CURRENT_BINARY_DIR}/test-files"
    SACCADE_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    SACCADE_CLI="$<TARGET_FILE:saccade>"
    SACCADE_HAVE_PCL_IO=$<BOOL:$<TARGET_EXISTS:saccade_io_pcl>>)
  add_test(NAME drivers COMMAND saccade_drivers_tests)
  set_tests_properties(drivers PROPERTIES TIMEOUT 900)
endif()

saccade_unity_build(saccade_drivers saccade_drivers_tests)
