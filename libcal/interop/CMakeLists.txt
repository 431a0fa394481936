# interop: export of a calibrated system to the files of other tools (URDF,
# the Universal Robots kinematics YAML, OpenCV / ROS camera YAML, the
# hand-eye for tf); docs/interop.md.
robocal_add_module(NAME interop
  SOURCES
    src/interop.cc
  DEPENDS util geometry kinematics sensor scene)
