# interop: export of a calibrated system to the files of other tools (URDF,
# the Universal Robots kinematics YAML, OpenCV / ROS camera YAML, the
# hand-eye for tf), and import of other tools' data sets (ROS-Industrial
# industrial_calibration, read with yaml-cpp; flange poses in a CSV);
# docs/interop.md.
robocal_add_module(NAME interop
  SOURCES
    src/interop.cc
    src/yaml_field.cc
    src/hand_eye_import.cc
    src/industrial_calibration_import.cc
    src/poses_csv_import.cc
  DEPENDS util geometry kinematics sensor scene
  PRIVATE_LIBRARIES yaml-cpp nlohmann_json::nlohmann_json ${OpenCV_LIBS})
