# Dispatch benchmark: the benchmark nodes (a frame source, a pass-through, a discarding sink),
# the saccade_bench_dispatch driver (which also runs gst-launch-1.0 for comparison), the `bench`
# target that runs it, and a smoke test that only checks it runs and reports (no timing).
set(SACCADE_BENCH_PLUGIN_DIR ${CMAKE_CURRENT_BINARY_DIR}/plugins)
saccade_add_plugin(NAME saccade_bench_nodes SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bench_nodes.cpp
                   OUTPUT_DIRECTORY ${SACCADE_BENCH_PLUGIN_DIR})

add_executable(saccade_bench_dispatch ${CMAKE_CURRENT_SOURCE_DIR}/dispatch_bench.cpp)
target_link_libraries(saccade_bench_dispatch PRIVATE saccade_core)
target_compile_definitions(saccade_bench_dispatch PRIVATE
  SACCADE_BENCH_PLUGIN="$<TARGET_FILE:saccade_bench_nodes>")
add_dependencies(saccade_bench_dispatch saccade_bench_nodes)

add_custom_target(bench
  COMMAND saccade_bench_dispatch
  DEPENDS saccade_bench_dispatch
  USES_TERMINAL
  COMMENT "Dispatch benchmark: saccade pass-through chain vs GStreamer identity")

add_test(NAME validate.saccade_bench_nodes
         COMMAND saccade validate $<TARGET_FILE:saccade_bench_nodes>)
add_test(NAME bench.dispatch.smoke
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/smoke_test.py
                 $<TARGET_FILE:saccade_bench_dispatch>)
set_tests_properties(bench.dispatch.smoke PROPERTIES TIMEOUT 120)

# System 1 (Ratajczak 2016) benchmark: the replay source of saccade_bench_nodes reads the
# recording with OpenCV and libsndfile; saccade_bench_spectral_residual compares
# saccade.saliency.spectral_residual with OpenCV contrib's; ratajczak2016_bench.py records the
# living room once, runs `saccade bench` on configs/ratajczak2016.yaml with the camera replaced
# by the replay source, and runs the comparison.
target_link_libraries(saccade_bench_nodes PRIVATE opencv_core opencv_imgcodecs PkgConfig::SNDFILE)

find_package(OpenCV QUIET COMPONENTS saliency)
if(OpenCV_saliency_FOUND OR TARGET opencv_saliency)
  add_executable(saccade_bench_spectral_residual
                 ${CMAKE_CURRENT_SOURCE_DIR}/spectral_residual_bench.cpp)
  target_link_libraries(saccade_bench_spectral_residual PRIVATE saccade_core opencv_core
                        opencv_imgproc opencv_imgcodecs opencv_saliency)
  target_compile_definitions(saccade_bench_spectral_residual PRIVATE
    SACCADE_SALIENCY_PLUGIN="$<TARGET_FILE:saccade_saliency>")
  add_dependencies(saccade_bench_spectral_residual saccade_saliency)
  set(SACCADE_BENCH_SR_ARGS --spectral-residual-bench $<TARGET_FILE:saccade_bench_spectral_residual>)
  set(SACCADE_BENCH_SR_TARGET saccade_bench_spectral_residual)
else()
  message(STATUS "OpenCV contrib's saliency module not found: the System 1 benchmark runs "
                 "without the spectral residual comparison")
endif()

set(SACCADE_RATAJCZAK2016_BENCH
    /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/ratajczak2016_bench.py
    --saccade $<TARGET_FILE:saccade> --bench-plugins ${SACCADE_BENCH_PLUGIN_DIR}
    --config ${CMAKE_SOURCE_DIR}/configs/ratajczak2016.yaml
    --recorder ${CMAKE_SOURCE_DIR}/configs/examples/sim_record_xtion.yaml ${SACCADE_BENCH_SR_ARGS})
add_custom_target(bench_ratajczak2016
  COMMAND ${SACCADE_RATAJCZAK2016_BENCH}
  DEPENDS saccade saccade_bench_nodes ${SACCADE_BENCH_SR_TARGET}
  USES_TERMINAL
  COMMENT "System 1 (Ratajczak 2016) at 640x480 on one thread, frames replayed from memory")
add_test(NAME bench.ratajczak2016.smoke
         COMMAND ${SACCADE_RATAJCZAK2016_BENCH} --smoke)
set_tests_properties(bench.ratajczak2016.smoke PROPERTIES TIMEOUT 600)

# System 3 (BILAS, Frintrop et al. 2005) benchmark: saccade.bench.scan_replay holds rendered
# laser scans in memory; frintrop_bilas_bench.py renders the office and corridor once at
# 361x211 and 721x420, runs `saccade bench` on configs/frintrop_bilas.yaml with the scanner
# replaced by the replay source, to the first focus and to 5 foci, with w() and with Itti's N().
saccade_add_plugin(NAME saccade_bench_laser
                   SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/frintrop_bench_nodes.cpp
                   OUTPUT_DIRECTORY ${SACCADE_BENCH_PLUGIN_DIR})
target_link_libraries(saccade_bench_laser PRIVATE opencv_core opencv_imgcodecs)
add_test(NAME validate.saccade_bench_laser
         COMMAND saccade validate $<TARGET_FILE:saccade_bench_laser>)
set(SACCADE_FRINTROP_BILAS_BENCH
    /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/frintrop_bilas_bench.py
    --saccade $<TARGET_FILE:saccade> --bench-plugins ${SACCADE_BENCH_PLUGIN_DIR}
    --config ${CMAKE_SOURCE_DIR}/configs/frintrop_bilas.yaml
    --scene ${CMAKE_SOURCE_DIR}/configs/scenes/office_corridor.yaml)
add_custom_target(bench_frintrop_bilas
  COMMAND ${SACCADE_FRINTROP_BILAS_BENCH}
  DEPENDS saccade saccade_bench_laser
  USES_TERMINAL
  COMMENT "System 3 (BILAS) at 361x211 and 721x420 on one thread, scans replayed from memory")
add_test(NAME bench.frintrop_bilas.smoke
         COMMAND ${SACCADE_FRINTROP_BILAS_BENCH} --smoke)
set_tests_properties(bench.frintrop_bilas.smoke PROPERTIES TIMEOUT 600)

# System 2 (Aguirre et al.) benchmark: saccade.bench.stereo_replay (bench_nodes.cpp) holds a
# recorded stereo pair and its disparity in memory; aguirre_bench.py records the scenes with 1,
# 3 and 5 people once, checks they are tracked, and runs `saccade bench` on
# configs/aguirre_interest.yaml with the camera replaced by the replay source, with SGBM at
# 320x240 and without stereo matching (the disparity replayed).
set(SACCADE_AGUIRRE_BENCH
    /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/aguirre_bench.py
    --saccade $<TARGET_FILE:saccade> --bench-plugins ${SACCADE_BENCH_PLUGIN_DIR}
    --config ${CMAKE_SOURCE_DIR}/configs/aguirre_interest.yaml
    --scenes ${CMAKE_SOURCE_DIR}/configs/scenes/eval/aguirre)
add_custom_target(bench_aguirre
  COMMAND ${SACCADE_AGUIRRE_BENCH}
  DEPENDS saccade saccade_bench_nodes
  USES_TERMINAL
  COMMENT "System 2 (Aguirre et al.) with 1, 3, 5 people on one thread, with and without SGBM")
add_test(NAME bench.aguirre.smoke COMMAND ${SACCADE_AGUIRRE_BENCH} --smoke)
set_tests_properties(bench.aguirre.smoke PROPERTIES TIMEOUT 600)

# System 4 (gist place recognition) micro-benchmark: saccade.features.gist and
# saccade.classify.adaboost through the plugin ABI at 320x240 and 640x480, all 1196 features and
# a model's selected ones: the trained place model on frames the pan-tilt sim renders of the
# apartment tour, with the rest of biron_places.yaml's chain (majority_vote, reject,
# active_view), and a synthetic 200-feature model (google-benchmark; `bench_gist` runs it).
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(saccade_bench_gist ${CMAKE_CURRENT_SOURCE_DIR}/gist_bench.cpp
                 ${CMAKE_SOURCE_DIR}/plugins/features/gist_features.cpp)
  target_include_directories(saccade_bench_gist PRIVATE ${CMAKE_SOURCE_DIR}/plugins/features)
  target_link_libraries(saccade_bench_gist PRIVATE saccade_core opencv_core opencv_imgproc
                        benchmark::benchmark)
  target_compile_definitions(saccade_bench_gist PRIVATE
    SACCADE_FEATURES_PLUGIN="$<TARGET_FILE:saccade_features>"
    SACCADE_CLASSIFY_PLUGIN="$<TARGET_FILE:saccade_classify>"
    SACCADE_DRIVERS_PLUGIN="$<TARGET_FILE:saccade_drivers>"
    SACCADE_FILTER_PLUGIN="$<TARGET_FILE:saccade_filter>"
    SACCADE_CONTROL_PLUGIN="$<TARGET_FILE:saccade_control>"
    SACCADE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_dependencies(saccade_bench_gist saccade_features saccade_classify saccade_drivers
                   saccade_filter saccade_control)
  add_custom_target(bench_gist
    COMMAND saccade_bench_gist
    DEPENDS saccade_bench_gist
    USES_TERMINAL
    COMMENT "System 4 (gist) features + classification per frame on one thread")
  # Runs every benchmark once, briefly: checks only that it runs (no timing).
  add_test(NAME bench.gist.smoke COMMAND saccade_bench_gist --benchmark_repetitions=1
                                         --benchmark_min_time=0.01)
else()
  message(STATUS "google-benchmark not found: no saccade_bench_gist")
endif()

# In the sanitizer build the benchmark smoke tests run without LeakSanitizer: its exit-time
# tracer crashes now and then in the multi-threaded `saccade bench` processes ("Tracer caught
# signal 11", an LSan failure before any leak is looked at), which fails the test for nothing
# the benchmark checks. AddressSanitizer and UBSan stay on; the node and graph tests check leaks.
if(SACCADE_SANITIZE)
  get_property(_bench_tests DIRECTORY PROPERTY TESTS)
  foreach(_test ${_bench_tests})
    if(_test MATCHES "^bench\\.")
      set_property(TEST ${_test} APPEND PROPERTY ENVIRONMENT
                   "ASAN_OPTIONS=detect_leaks=0:abort_on_error=0")
    endif()
  endforeach()
endif()
