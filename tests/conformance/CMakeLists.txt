# Conformance tests: deliberately broken plugins (broken/), a known-good one (good/), a doctest
# executable asserting that the right check reports each defect, and `saccade validate` on every
# plugin the project builds.
set(SACCADE_CONFORMANCE_TEST_PLUGIN_DIR ${CMAKE_CURRENT_BINARY_DIR}/plugins)

file(GLOB _broken_sources CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/broken/*.c ${CMAKE_CURRENT_SOURCE_DIR}/broken/*.cpp)
set(_test_plugins "")
file(GLOB _good_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/good/*.c)
foreach(src ${_broken_sources} ${_good_sources})
  get_filename_component(stem ${src} NAME_WE)
  if(src MATCHES "/good/good\\.c$")
    set(target conformance_good)
  elseif(src MATCHES "/good/")
    set(target conformance_good_${stem})
  else()
    set(target broken_${stem})
  endif()
  if(stem STREQUAL "extra_export")
    # Deliberately without saccade_add_plugin: default visibility, no version script.
    add_library(${target} MODULE ${src})
    target_link_libraries(${target} PRIVATE Saccade::sdk)
    set_target_properties(${target} PROPERTIES PREFIX "lib"
      LIBRARY_OUTPUT_DIRECTORY ${SACCADE_CONFORMANCE_TEST_PLUGIN_DIR})
  else()
    saccade_add_plugin(NAME ${target} SOURCES ${src}
      OUTPUT_DIRECTORY ${SACCADE_CONFORMANCE_TEST_PLUGIN_DIR})
  endif()
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/broken)
  list(APPEND _test_plugins ${target})
endforeach()

add_executable(saccade_conformance_tests ${CMAKE_SOURCE_DIR}/tests/doctest_main.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/conformance_test.cpp)
target_link_libraries(saccade_conformance_tests PRIVATE saccade_conformance doctest::doctest
  nlohmann_json::nlohmann_json)
target_compile_definitions(saccade_conformance_tests PRIVATE
  SACCADE_CONFORMANCE_TEST_PLUGIN_DIR="${SACCADE_CONFORMANCE_TEST_PLUGIN_DIR}"
  SACCADE_EXECUTABLE="$<TARGET_FILE:saccade>")
add_dependencies(saccade_conformance_tests saccade ${_test_plugins})
add_test(NAME conformance COMMAND saccade_conformance_tests)

# Every plugin the project builds must pass `saccade validate`.
get_property(_first_party GLOBAL PROPERTY SACCADE_FIRST_PARTY_PLUGINS)
set(_validated ${_first_party})
if(TARGET saccade_example_c)
  list(APPEND _validated saccade_example_c)
endif()
foreach(t ${_validated})
  if(TARGET ${t})
    add_test(NAME validate.${t} COMMAND saccade validate $<TARGET_FILE:${t}>)
  endif()
endforeach()

saccade_unity_build(saccade_conformance_tests)

# In a ThreadSanitizer build (the tsan preset) a race between instances fails the threading
# check, also when TSan only reports and lets the check finish (halt_on_error=0).
if(SACCADE_SANITIZE_THREAD AND TARGET broken_racy_counter)
  add_test(NAME validate.tsan_sees_a_race
           COMMAND saccade validate $<TARGET_FILE:broken_racy_counter> --check threading)
  set_tests_properties(validate.tsan_sees_a_race PROPERTIES
      ENVIRONMENT "TSAN_OPTIONS=halt_on_error=0:suppressions=${CMAKE_SOURCE_DIR}/tests/support/tsan.supp"
      PASS_REGULAR_EXPRESSION "failed +threading.concurrent_instances.*reported 'passed' but its process then exited with status 66"
      FAIL_REGULAR_EXPRESSION "passed +threading")
endif()

# Nodes whose vector inputs have a layout the validator cannot make up (a camera geometry, a
# plan-view grid), checked with files for those ports (--input): without them their dataflow
# checks are skipped ("process refused every synthesized input").
if(TARGET saccade_people)
  set(_inputs ${CMAKE_CURRENT_SOURCE_DIR}/inputs)
  add_test(NAME validate.saccade_people.plan_view_with_inputs
           COMMAND saccade validate saccade.people.plan_view
                   --input camera=${_inputs}/camera_320x240.json)
  set_tests_properties(validate.saccade_people.plan_view_with_inputs PROPERTIES
                       PASS_REGULAR_EXPRESSION "passed   determinism"
                       FAIL_REGULAR_EXPRESSION "refused every synthesized input|refused the synthesized input")
  add_test(NAME validate.saccade_people.candidates_with_inputs
           COMMAND saccade validate saccade.people.candidates
                   --input grid=${_inputs}/plan_grid_64x48.json --input camera=${_inputs}/camera_320x240.json)
  set_tests_properties(validate.saccade_people.candidates_with_inputs PROPERTIES
                       PASS_REGULAR_EXPRESSION "passed   determinism"
                       FAIL_REGULAR_EXPRESSION "refused every synthesized input|refused the synthesized input")
  # Bad --input values, each refused before any check runs with what was wrong: NAME, the
  # message (a regular expression), then the validate arguments.
  function(saccade_validate_refused name message)
    add_test(NAME ${name} COMMAND saccade validate ${ARGN})
    set_tests_properties(${name} PROPERTIES PASS_REGULAR_EXPRESSION "${message}"
                         FAIL_REGULAR_EXPRESSION "passed  ")
  endfunction()
  # A port the node does not have, named with its inputs.
  saccade_validate_refused(validate.input_unknown_port
      "has no input 'camra' \\(did you mean 'camera'\\?\\); its inputs: points, camera"
      saccade.people.plan_view --input camra=${_inputs}/camera_320x240.json)
  saccade_validate_refused(validate.input_wrong_file_type
      "--input points=.*camera_320x240.json: .*port 'points' takes saccade.points; expected a file ending in pcd"
      saccade.people.plan_view --input points=${_inputs}/camera_320x240.json)
  saccade_validate_refused(validate.input_missing_file
      "--input camera=no_such_camera.json: no such file"
      saccade.people.plan_view --input camera=no_such_camera.json)
  saccade_validate_refused(validate.input_malformed
      "--input 'camera': expected PORT=FILE"
      saccade.people.plan_view --input camera)
  saccade_validate_refused(validate.input_needs_one_node
      "--input feeds one node: give LIB.so:ID or the node id"
      $<TARGET_FILE:saccade_people> --input camera=${_inputs}/camera_320x240.json)
endif()

# A node that cannot be created with its defaults, checked with the values it needs (--param).
if(TARGET saccade_fuzzy)
  add_test(NAME validate.saccade_fuzzy.engine_with_rules
           COMMAND saccade validate saccade.fuzzy.engine
                   --param rules=${CMAKE_SOURCE_DIR}/configs/rules/interest.fll)
  set_tests_properties(validate.saccade_fuzzy.engine_with_rules PROPERTIES
                       FAIL_REGULAR_EXPRESSION "create with the default")
  # A misspelt param of a node id is refused before any check runs, with a suggestion.
  add_test(NAME validate.param_misspelt
           COMMAND saccade validate saccade.fuzzy.engine --param rulez=x)
  set_tests_properties(validate.param_misspelt PROPERTIES
                       PASS_REGULAR_EXPRESSION "--param rulez=x: unknown param 'rulez' \\(did you mean 'rules'\\?\\)"
                       FAIL_REGULAR_EXPRESSION "passed  ")
endif()
