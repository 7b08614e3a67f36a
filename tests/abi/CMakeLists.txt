# The ABI header test: saccade.h compiles as strict C99 and as C++20 with every warning an error,
# and both languages see the same layout.
set(_strict -Wall -Wextra -pedantic -Werror)

add_library(saccade_abi_c99 OBJECT abi_c99.c)
target_include_directories(saccade_abi_c99 PRIVATE ${CMAKE_SOURCE_DIR}/sdk/include)
set_target_properties(saccade_abi_c99 PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                                                 C_EXTENSIONS OFF)
target_compile_options(saccade_abi_c99 PRIVATE -std=c99 ${_strict})

add_library(saccade_abi_cxx20 OBJECT abi_cxx20.cpp)
target_include_directories(saccade_abi_cxx20 PRIVATE ${CMAKE_SOURCE_DIR}/sdk/include)
set_target_properties(saccade_abi_cxx20 PROPERTIES CXX_STANDARD 20 CXX_STANDARD_REQUIRED ON
                                                   CXX_EXTENSIONS OFF)
target_compile_options(saccade_abi_cxx20 PRIVATE ${_strict})

add_executable(saccade_abi_tests abi_layout_test.cpp ${CMAKE_SOURCE_DIR}/tests/doctest_main.cpp
               $<TARGET_OBJECTS:saccade_abi_c99> $<TARGET_OBJECTS:saccade_abi_cxx20>)
target_include_directories(saccade_abi_tests PRIVATE ${CMAKE_SOURCE_DIR}/sdk/include)
target_link_libraries(saccade_abi_tests PRIVATE doctest::doctest)
add_test(NAME abi.header COMMAND saccade_abi_tests)
