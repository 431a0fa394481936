# sensor: the plugin interfaces (sensor_model.h: SensorModel, ProjectiveSensor,
# PointSensor; target_model.h: TargetModel, PointTarget, SurfaceTarget) and the
# small PinholeSensor; doubles, Eigen and std types.
robocal_add_module(NAME sensor
  SOURCES
    src/sensor_model.cc
  PUBLIC_LIBRARIES Eigen3::Eigen)
