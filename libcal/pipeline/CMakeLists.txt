# pipeline: the process-wide plugin registry and everything that creates
# sensors and targets through it (robocal/plugin_context.h), and the one
# calibration pipeline dataset -> start values -> initialisation -> adjustment
# -> result (robocal/camera_calibration.h). The only module, besides app/,
# that may name GlobalPluginRegistry().
robocal_add_module(NAME pipeline
  SOURCES
    src/plugin_context.cc
    src/camera_calibration.cc
  DEPENDS util geometry kinematics sensor plugin scene estimation adjustment detection simulation
          evaluation)
