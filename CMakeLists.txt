cmake_minimum_required(VERSION 3.18)
# C is enabled on purpose: Debian's VTK and PCL CMake configs fail without it.
project(robocal VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

include(GNUInstallDirs)
option(ROBOCAL_BUILD_TESTS "Build the test suite" ON)

# Where plugins land in the build tree and in an install; the host searches both.
set(ROBOCAL_PLUGIN_BUILD_DIR ${CMAKE_BINARY_DIR}/plugins)
set(ROBOCAL_PLUGIN_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/robocal/plugins)
set(ROBOCAL_SHARE_INSTALL_DIR ${CMAKE_INSTALL_DATADIR}/robocal)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d features2d)
find_package(nlohmann_json 3 REQUIRED)
find_package(yaml-cpp REQUIRED)  # libyaml-cpp-dev: interop import (target yaml-cpp)
find_package(tinyxml2 REQUIRED)  # libtinyxml2-dev: robots from URDF (kinematics)
find_package(CLI11 CONFIG QUIET)

include(cmake/RobocalLinker.cmake)
include(cmake/RobocalSanitizers.cmake)
include(cmake/RobocalWarnings.cmake)
include(cmake/RobocalPlugin.cmake)
include(cmake/RobocalModules.cmake)

add_subdirectory(libcal)
add_subdirectory(plugins)
add_subdirectory(app)

# `robocal` and every shipped plugin: what the README's main job runs.
get_property(robocal_shipped_plugins GLOBAL PROPERTY ROBOCAL_SHIPPED_PLUGINS)
add_custom_target(robocal_with_plugins DEPENDS robocal ${robocal_shipped_plugins})

if(ROBOCAL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  add_subdirectory(fuzz)
endif()

include(cmake/RobocalInstall.cmake)
