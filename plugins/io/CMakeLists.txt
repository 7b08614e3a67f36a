# saccade_io: file sources and sinks, and the overlay renderer (OpenCV, libsndfile, nlohmann-json).
# saccade_io_pcl: the PCD source and writer, alone in their own library so that PCL's headers,
# link and VTK dependency stay out of everything else.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)

set(SACCADE_IO_NODES video_source image_sequence_source wav_source image_writer video_writer
  jsonl_writer wav_writer overlay text_source)
set(_io_sources plugin.cpp)
foreach(node ${SACCADE_IO_NODES})
  list(APPEND _io_sources ${node}.cpp)
endforeach()
saccade_add_plugin(NAME saccade_io SOURCES ${_io_sources}
  LIBRARIES opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio PkgConfig::SNDFILE
    nlohmann_json::nlohmann_json)
set_property(GLOBAL APPEND PROPERTY SACCADE_FIRST_PARTY_PLUGINS saccade_io)

if(BUILD_TESTING)
  set(_io_tests "")
  foreach(node ${SACCADE_IO_NODES})
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${node}_test.cpp)
      list(APPEND _io_tests ${node}_test.cpp)
    endif()
  endforeach()
  add_executable(saccade_io_tests ${CMAKE_SOURCE_DIR}/tests/doctest_main.cpp ${_io_tests})
  target_link_libraries(saccade_io_tests PRIVATE saccade_test_harness opencv_imgproc
    opencv_imgcodecs opencv_videoio PkgConfig::SNDFILE nlohmann_json::nlohmann_json)
  add_dependencies(saccade_io_tests saccade_io)
  target_compile_definitions(saccade_io_tests PRIVATE
    SACCADE_TEST_PLUGIN="$<TARGET_FILE:saccade_io>"
    SACCADE_TEST_DIR="${CMAKE_CURRENT_BINARY_DIR}/test-files")
  add_test(NAME io COMMAND saccade_io_tests)
endif()

# PCL's CMake config pulls in VTK, whose VTK::mpi target needs MPI::MPI_C: find MPI first.
# Only the components the PCD nodes use.
find_package(MPI COMPONENTS C)
find_package(PCL 1.10 QUIET COMPONENTS common io)
if(PCL_FOUND)
  saccade_add_plugin(NAME saccade_io_pcl SOURCES pcl_plugin.cpp pcd_source.cpp pcd_writer.cpp
    LIBRARIES ${PCL_LIBRARIES})
  target_include_directories(saccade_io_pcl SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_compile_definitions(saccade_io_pcl PRIVATE ${PCL_DEFINITIONS})
  set_property(GLOBAL APPEND PROPERTY SACCADE_FIRST_PARTY_PLUGINS saccade_io_pcl)
  if(BUILD_TESTING)
    add_executable(saccade_io_pcl_tests ${CMAKE_SOURCE_DIR}/tests/doctest_main.cpp
      pcd_source_test.cpp pcd_writer_test.cpp)
    target_link_libraries(saccade_io_pcl_tests PRIVATE saccade_test_harness ${PCL_LIBRARIES})
    target_include_directories(saccade_io_pcl_tests SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
    add_dependencies(saccade_io_pcl_tests saccade_io_pcl)
    target_compile_definitions(saccade_io_pcl_tests PRIVATE
      SACCADE_TEST_PLUGIN="$<TARGET_FILE:saccade_io_pcl>"
      SACCADE_TEST_DIR="${CMAKE_CURRENT_BINARY_DIR}/test-files-pcl")
    add_test(NAME io_pcl COMMAND saccade_io_pcl_tests)
  endif()
else()
  message(STATUS "PCL (common, io) not found: the PCD nodes (saccade_io_pcl) are not built; "
    "install libpcl-dev (scripts/install-deps.sh)")
endif()

saccade_unity_build(saccade_io saccade_io_tests saccade_io_pcl saccade_io_pcl_tests)
