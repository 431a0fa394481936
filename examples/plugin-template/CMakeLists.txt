# An out-of-tree robocal plugin: a 3 x 3 grid target. Build it against an
# installed robocal (docs/plugins.md):
#
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<robocal prefix>
#   cmake --build build
#   ROBOCAL_PLUGIN_PATH=$PWD/build robocal plugins
cmake_minimum_required(VERSION 3.18)
project(robocal_grid_plugin VERSION 1.0.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(robocal 0.1 REQUIRED)

# librobocal_grid3x3.so in this build folder (and, on install,
# <prefix>/${ROBOCAL_PLUGIN_INSTALL_DIR}).
robocal_add_plugin(grid3x3 SOURCES grid3x3_plugin.cc)
