# The SDK: headers a plugin author needs, the CMake package, and the conformance library.
add_library(saccade_sdk INTERFACE)
add_library(Saccade::sdk ALIAS saccade_sdk)
# Installed as Saccade::sdk too, the name saccade_add_plugin() links in both cases.
set_target_properties(saccade_sdk PROPERTIES EXPORT_NAME sdk)
target_include_directories(saccade_sdk INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(saccade_sdk INTERFACE cxx_std_20)

include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/SaccadePlugin.cmake)

install(DIRECTORY include/saccade DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.h" PATTERN "*.hpp")
install(TARGETS saccade_sdk EXPORT SaccadeTargets)
install(EXPORT SaccadeTargets NAMESPACE Saccade::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Saccade)

include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/SaccadeConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/SaccadeConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Saccade)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/SaccadeConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES
  ${CMAKE_CURRENT_BINARY_DIR}/SaccadeConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/SaccadeConfigVersion.cmake
  cmake/SaccadePlugin.cmake
  cmake/saccade-plugin.map
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Saccade)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/conformance/CMakeLists.txt)
  add_subdirectory(conformance)
endif()
