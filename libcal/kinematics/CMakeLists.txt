# kinematics: the robot model (DHHM), forward kinematics and its Jacobian
# (eqs. 5-13), robot files, parameter selection, inverse kinematics;
# robots from URDF (tinyxml2) and their conversion to DHHM; internal/robot_io_json.h
# lets the dataset reader parse an inline robot.
robocal_add_module(NAME kinematics
  SOURCES
    src/robot_model.cc
    src/kinematics.cc
    src/kinematics_jacobian.cc
    src/joint_coupling.cc
    src/robot_io.cc
    src/serial_chain.cc
    src/dhhm_conversion.cc
    src/urdf_robot.cc
    src/parameter_selection.cc
    src/inverse_kinematics.cc
    src/model_inverse_kinematics.cc
  DEPENDS util geometry
  PRIVATE_LIBRARIES Ceres::ceres nlohmann_json::nlohmann_json tinyxml2::tinyxml2)
