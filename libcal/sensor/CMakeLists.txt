# sensor: the plugin interfaces SensorModel and TargetModel, and the small
# PinholeSensor; header only, doubles, Eigen and std types.
robocal_add_module(NAME sensor
  PUBLIC_LIBRARIES Eigen3::Eigen)
