# First-party plugins: one folder = one plugin library. Each lands in ${SACCADE_BUILD_PLUGIN_DIR}.
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${SACCADE_BUILD_PLUGIN_DIR})
# Every first-party plugin target, for the conformance tests.
set_property(GLOBAL PROPERTY SACCADE_FIRST_PARTY_PLUGINS "")
file(GLOB _plugin_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${_plugin_dirs})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# Installed plugins land where the installed host looks for them.
get_property(_first_party GLOBAL PROPERTY SACCADE_FIRST_PARTY_PLUGINS)
if(_first_party)
  install(TARGETS ${_first_party} LIBRARY DESTINATION ${SACCADE_INSTALL_PLUGIN_DIR})
endif()
