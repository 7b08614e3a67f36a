# saccade_add_plugin(NAME <target> SOURCES <files...> [LIBRARIES <libs...>] [OUTPUT_DIRECTORY <dir>])
#
# Builds a Saccade plugin library: a MODULE library named lib<target>.so with hidden visibility
# and a linker version script so that `saccade_entry` is the only exported symbol.
# Used in tree and, installed, through find_package(Saccade).
function(saccade_add_plugin)
  # Found relative to this file, so it works in tree (called from any directory) and installed.
  set(_saccade_plugin_map "${CMAKE_CURRENT_FUNCTION_LIST_DIR}/saccade-plugin.map")
  cmake_parse_arguments(ARG "" "NAME;OUTPUT_DIRECTORY" "SOURCES;LIBRARIES" ${ARGN})
  if(NOT ARG_NAME)
    message(FATAL_ERROR "saccade_add_plugin: NAME is required")
  endif()
  if(NOT ARG_SOURCES)
    message(FATAL_ERROR "saccade_add_plugin(${ARG_NAME}): SOURCES is required")
  endif()
  add_library(${ARG_NAME} MODULE ${ARG_SOURCES})
  target_link_libraries(${ARG_NAME} PRIVATE Saccade::sdk ${ARG_LIBRARIES})
  set_target_properties(${ARG_NAME} PROPERTIES
    PREFIX "lib"
    C_VISIBILITY_PRESET hidden
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  target_link_options(${ARG_NAME} PRIVATE
    "-Wl,--version-script=${_saccade_plugin_map}" "-Wl,--no-undefined")
  set_property(TARGET ${ARG_NAME} APPEND PROPERTY LINK_DEPENDS "${_saccade_plugin_map}")
  if(ARG_OUTPUT_DIRECTORY)
    set_target_properties(${ARG_NAME} PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${ARG_OUTPUT_DIRECTORY}")
  endif()
endfunction()
