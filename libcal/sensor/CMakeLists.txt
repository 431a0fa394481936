# sensor: the plugin interfaces (sensor_model.h: SensorModel, ProjectiveSensor,
# PointSensor; target_model.h: TargetModel, PointTarget, SurfaceTarget), the
# small PinholeSensor and the SurfaceIndex of a SurfaceTarget; doubles, Eigen
# and std types.
robocal_add_module(NAME sensor
  SOURCES
    src/sensor_model.cc
    src/surface_target_index.cc
  DEPENDS geometry
  PUBLIC_LIBRARIES Eigen3::Eigen)
