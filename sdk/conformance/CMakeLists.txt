# The conformance kit: the checks of `saccade validate`, as a library.
file(GLOB SACCADE_CONFORMANCE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(saccade_conformance STATIC ${SACCADE_CONFORMANCE_SOURCES})
add_library(Saccade::conformance ALIAS saccade_conformance)
target_include_directories(saccade_conformance PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# saccade_core is defined later (core/ comes after sdk/); targets resolve at generate time.
target_link_libraries(saccade_conformance
  PUBLIC saccade_core
  PRIVATE nlohmann_json::nlohmann_json Threads::Threads ${CMAKE_DL_LIBS})

saccade_unity_build(saccade_conformance)
