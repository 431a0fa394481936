# scene: what a calibration is about: datasets (docs/dataset-format.md), the
# system state, its parameter blocks (parameter_blocks.h; their names follow
# util's parameter_name.h), simulation scenarios.
robocal_add_module(NAME scene
  SOURCES
    src/dataset.cc
    src/dataset_robot.cc
    src/dataset_sections.cc
    src/dataset_stations.cc
    src/dataset_save.cc
    src/parameter_blocks.cc
    src/builtin_parameter_blocks.cc
    src/system_state.cc
    src/scenario_io.cc
  DEPENDS util geometry kinematics sensor plugin
  PRIVATE_LIBRARIES nlohmann_json::nlohmann_json)
