# estimation: estimators that need no calibration problem: degeneracy of a
# normal matrix, plate pose by PnP.
robocal_add_module(NAME estimation
  SOURCES
    src/degeneracy.cc
    src/plate_pose.cc
  DEPENDS util geometry sensor
  PRIVATE_LIBRARIES ${OpenCV_LIBS})
