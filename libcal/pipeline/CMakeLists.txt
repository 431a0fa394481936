# pipeline: the process-wide plugin registry and everything that creates
# sensors and targets through it (robocal/plugin_context.h). The only module,
# besides app/, that may name GlobalPluginRegistry().
robocal_add_module(NAME pipeline
  SOURCES
    src/plugin_context.cc
  DEPENDS util plugin scene simulation)
