# saccade_fuzzy: fuzzy inference over fuzzylite 6.0 (LGPL, linked dynamically): the engine node
# of Aguirre et al. §3.2, its rule base read from FLL (configs/rules/interest.fll).
pkg_check_modules(FUZZYLITE REQUIRED IMPORTED_TARGET fuzzylite)

saccade_add_plugin(NAME saccade_fuzzy
  SOURCES plugin.cpp engine.cpp fll.cpp
  LIBRARIES PkgConfig::FUZZYLITE)
set_property(GLOBAL APPEND PROPERTY SACCADE_FIRST_PARTY_PLUGINS saccade_fuzzy)

if(BUILD_TESTING)
  find_program(FUZZYLITE_CLI fuzzylite)
  add_executable(saccade_fuzzy_tests ${CMAKE_SOURCE_DIR}/tests/doctest_main.cpp
    engine_test.cpp)
  target_link_libraries(saccade_fuzzy_tests PRIVATE saccade_test_harness Threads::Threads)
  add_dependencies(saccade_fuzzy_tests saccade_fuzzy)
  target_compile_definitions(saccade_fuzzy_tests PRIVATE
    SACCADE_TEST_PLUGIN="$<TARGET_FILE:saccade_fuzzy>"
    SACCADE_TEST_DIR="${CMAKE_CURRENT_BINARY_DIR}/test_scratch"
    SACCADE_FUZZY_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    SACCADE_INTEREST_FLL="${CMAKE_SOURCE_DIR}/configs/rules/interest.fll"
    SACCADE_FUZZYLITE_CLI="$<$<BOOL:${FUZZYLITE_CLI}>:${FUZZYLITE_CLI}>")
  add_test(NAME fuzzy COMMAND saccade_fuzzy_tests)
endif()

saccade_unity_build(saccade_fuzzy_tests)
