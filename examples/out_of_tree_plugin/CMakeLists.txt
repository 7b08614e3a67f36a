# A Saccade plugin built out of tree, the way a third party builds one: nothing here comes from
# the Saccade source tree, only from the installed SDK found by find_package.
#
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/where/saccade/is/installed
#   cmake --build build
#   saccade validate build/libexample_frame_difference.so
cmake_minimum_required(VERSION 3.25)
project(example_frame_difference VERSION 1.0.0 LANGUAGES CXX)

# Headers (saccade.h, plugin.hpp) and saccade_add_plugin(); 0.1 accepts any 0.x SDK >= 0.1.
find_package(Saccade 0.1 REQUIRED)

# A MODULE library with hidden visibility and a version script: only saccade_entry is exported.
saccade_add_plugin(NAME example_frame_difference SOURCES frame_difference.cpp)
target_compile_options(example_frame_difference PRIVATE -Wall -Wextra)

# Installed plugins go where `saccade` searches by default.
install(TARGETS example_frame_difference LIBRARY DESTINATION ${SACCADE_PLUGIN_INSTALL_DIR})
