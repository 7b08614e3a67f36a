# Project-wide tests: ABI header compilation, conformance of every plugin, the broken plugins.
if(NOT BUILD_TESTING)
  return()
endif()
foreach(dir abi plugins plugins_graph conformance cli_node graph bench config systems)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
