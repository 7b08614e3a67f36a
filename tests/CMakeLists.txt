# Project-wide tests: ABI header compilation, conformance of every plugin, the broken plugins;
# support/ is the header every plugin folder's tests share.
if(NOT BUILD_TESTING)
  return()
endif()
foreach(dir support abi plugins plugins_graph conformance cli_node graph bench config systems train)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
