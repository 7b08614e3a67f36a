cmake_minimum_required(VERSION 3.25)
# C is needed by the pure-C example plugin and the C99 header test (and later by PCL's MPI).
project(saccade VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 99)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

include(GNUInstallDirs)
include(CTest)

option(SACCADE_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
if(SACCADE_SANITIZE)
  # -O0 with line tables only (-g1): half the compile time of -O1 -g, which matters since every
  # target is built twice in CI. The simulator's render loops are the exception (-O1 in
  # plugins/sim), or its renders make the suite slow.
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined -g1)
  add_link_options(-fsanitize=address,undefined)
endif()
# ThreadSanitizer (the tsan preset): the host's worker pool and the validator's concurrent
# instances. Not combinable with AddressSanitizer, hence an option of its own.
option(SACCADE_SANITIZE_THREAD "Build with ThreadSanitizer" OFF)
if(SACCADE_SANITIZE_THREAD)
  if(SACCADE_SANITIZE)
    message(FATAL_ERROR "SACCADE_SANITIZE (ASan + UBSan) and SACCADE_SANITIZE_THREAD (TSan) "
                        "cannot be combined; configure one build tree for each")
  endif()
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer -O1 -g1)
  add_link_options(-fsanitize=thread)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

# Where the build tree puts things: the host finds plugins here when run from the build tree.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(SACCADE_BUILD_PLUGIN_DIR ${CMAKE_BINARY_DIR}/plugins)
set(SACCADE_INSTALL_PLUGIN_DIR ${CMAKE_INSTALL_LIBDIR}/saccade/plugins)

find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(doctest REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SNDFILE REQUIRED IMPORTED_TARGET sndfile)
find_package(Threads REQUIRED)

add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-Wall> $<$<COMPILE_LANGUAGE:CXX>:-Wextra>)

# Unity builds: a target's sources compiled a few at a time in one translation unit. The heavy
# headers (OpenCV, nlohmann-json, CLI11, doctest) then cost once per batch instead of once per
# file; the CLI's eleven files take 72 s of CPU instead of 198 s. Each source keeps a unity-safe
# shape (no two files of a target define the same name at namespace scope). Off for debugging
# a single file's compile errors: -DSACCADE_UNITY_BUILD=OFF.
option(SACCADE_UNITY_BUILD "Compile each target's sources in batches" ON)
function(saccade_unity_build)
  if(NOT SACCADE_UNITY_BUILD)
    return()
  endif()
  foreach(target ${ARGN})
    if(NOT TARGET ${target})
      continue()
    endif()
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 6)
    # The doctest main must see DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN before doctest.h is included.
    set_source_files_properties(${CMAKE_SOURCE_DIR}/tests/doctest_main.cpp
      TARGET_DIRECTORY ${target} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
  endforeach()
endfunction()

add_subdirectory(sdk)
add_subdirectory(core)
add_subdirectory(plugins)
add_subdirectory(examples)
add_subdirectory(tests)
