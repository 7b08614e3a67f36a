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
