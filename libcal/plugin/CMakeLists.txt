# plugin: the plugin ABI and PluginRegistry (search, dlopen, ABI and build
# tag checks). The process-wide registry is in pipeline.
robocal_add_module(NAME plugin
  SOURCES
    src/plugin_registry.cc
  DEPENDS util sensor
  PUBLIC_LIBRARIES Ceres::ceres
  PRIVATE_LIBRARIES ${CMAKE_DL_LIBS}
  PRIVATE_DEFINITIONS
    ROBOCAL_BUILD_PLUGIN_DIR="${ROBOCAL_PLUGIN_BUILD_DIR}"
    ROBOCAL_INSTALL_PREFIX="${CMAKE_INSTALL_PREFIX}"
    ROBOCAL_INSTALL_PLUGIN_DIR="${ROBOCAL_PLUGIN_INSTALL_DIR}")
