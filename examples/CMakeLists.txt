# Examples. In tree the pure-C plugin and the embedded host are built; the out-of-tree C++
# plugin is built the way a third party would build it — against an installed SDK — by the
# sdk.out_of_tree test.
add_subdirectory(c_plugin)
add_subdirectory(embed_host)

if(BUILD_TESTING)
  # The out-of-tree build must use the same instrumentation as the tree (under the debug preset:
  # ASan + UBSan), or the plugin could not be loaded by, or linked like, the host. Take the
  # plain options the top level adds to every target; generator expressions do not travel.
  get_directory_property(_top_compile_options DIRECTORY ${CMAKE_SOURCE_DIR} COMPILE_OPTIONS)
  get_directory_property(_top_link_options DIRECTORY ${CMAKE_SOURCE_DIR} LINK_OPTIONS)
  list(FILTER _top_compile_options EXCLUDE REGEX "\\$<")
  list(FILTER _top_link_options EXCLUDE REGEX "\\$<")
  string(JOIN " " _oot_cxx_flags ${CMAKE_CXX_FLAGS} ${_top_compile_options})
  string(JOIN " " _oot_link_flags ${CMAKE_MODULE_LINKER_FLAGS} ${_top_link_options})
  string(STRIP "${_oot_cxx_flags}" _oot_cxx_flags)
  string(STRIP "${_oot_link_flags}" _oot_link_flags)

  add_test(NAME sdk.out_of_tree
    COMMAND bash ${CMAKE_SOURCE_DIR}/tests/sdk/out_of_tree.sh
      --build-dir ${CMAKE_BINARY_DIR}
      --source ${CMAKE_CURRENT_SOURCE_DIR}/out_of_tree_plugin
      --work ${CMAKE_CURRENT_BINARY_DIR}/out_of_tree
      --cmake ${CMAKE_COMMAND}
      --generator ${CMAKE_GENERATOR}
      --build-type "${CMAKE_BUILD_TYPE}"
      --cxx ${CMAKE_CXX_COMPILER}
      --launcher "${CMAKE_CXX_COMPILER_LAUNCHER}"
      --cxx-flags "${_oot_cxx_flags}"
      --link-flags "${_oot_link_flags}")
  # Installs into and builds under its own work directory; nothing else may run there at once.
  set_tests_properties(sdk.out_of_tree PROPERTIES RESOURCE_LOCK sdk_out_of_tree TIMEOUT 600)
endif()
