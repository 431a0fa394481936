# simulation: scenario -> observation-level dataset plus truth.json
# (docs/simulation.md).
robocal_add_module(NAME simulation
  SOURCES
    src/simulator.cc
    src/truth_io.cc
  DEPENDS util geometry kinematics sensor scene
  PRIVATE_LIBRARIES nlohmann_json::nlohmann_json)
