# The camera sensor plugin (docs/camera-models.md). The model math lives in
# header-only files (camera_model.h, division_distortion.h,
# polynomial_distortion.h); the tests reach it through the loaded plugin.
robocal_add_plugin(camera
  SOURCES camera_plugin.cc camera_sensor.cc camera_config.cc camera_parameters.cc
  LIBRARIES nlohmann_json::nlohmann_json)
