# scene: what a calibration is about: datasets (docs/dataset-format.md), the
# system state and its parameter names, simulation scenarios.
robocal_add_module(NAME scene
  SOURCES
    src/dataset.cc
    src/dataset_robot.cc
    src/dataset_sections.cc
    src/dataset_stations.cc
    src/dataset_save.cc
    src/system_state.cc
    src/scenario_io.cc
  DEPENDS util geometry kinematics sensor plugin
  PRIVATE_LIBRARIES nlohmann_json::nlohmann_json)
