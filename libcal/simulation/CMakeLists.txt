# simulation: scenario -> observation-level dataset plus truth.json, and the
# scan simulator of the 3D path (docs/simulation.md).
find_package(Threads REQUIRED)
robocal_add_module(NAME simulation
  SOURCES
    src/simulator.cc
    src/truth_io.cc
    src/scan_simulator.cc
    src/scan_simulation.cc
  DEPENDS util geometry kinematics sensor pointcloud scene
  PRIVATE_LIBRARIES nlohmann_json::nlohmann_json Threads::Threads)
