# The camera sensor plugin (docs/camera-models.md). The model math lives in
# header-only files (camera_model.h, division_distortion.h,
# polynomial_distortion.h), instantiated once per model in the table of
# distortion_models.cc; the tests reach it through the loaded plugin.
robocal_add_plugin(camera
  SOURCES camera_plugin.cc camera_sensor.cc camera_config.cc distortion_models.cc
  LIBRARIES nlohmann_json::nlohmann_json)
# The projection and its derivatives, evaluated for every residual of the
# reprojection cost: without UBSan in sanitized trees
# (cmake/RobocalSanitizers.cmake, robocal_exclude_from_ubsan).
robocal_exclude_from_ubsan(distortion_models.cc)
