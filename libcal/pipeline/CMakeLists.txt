# pipeline: the process-wide plugin registry and everything that creates
# sensors and targets through it (robocal/plugin_context.h), and the one
# calibration pipeline dataset -> start values -> initialisation -> adjustment
# -> result, for cameras (robocal/camera_calibration.h) and 3D scans
# (robocal/scan_pipeline.h), chosen by the sensor kind in one entry
# (robocal/run_calibration.h); the registry of sensor kinds with files of their
# own (robocal/sensor_kind_registry.h). The only module, besides app/,
# that may name GlobalPluginRegistry().
robocal_add_module(NAME pipeline
  SOURCES
    src/plugin_context.cc
    src/pipeline_setup.cc
    src/camera_calibration.cc
    src/scan_noise.cc
    src/scan_pipeline.cc
    src/run_calibration.cc
    src/simulated_scan_evaluation.cc
    src/sensor_kind_registry.cc
  DEPENDS util geometry kinematics pointcloud sensor plugin scene estimation adjustment detection simulation
          evaluation matching
  PRIVATE_LIBRARIES nlohmann_json::nlohmann_json)
