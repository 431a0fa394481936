# The structured-light 3D sensor plugin (structured_light_sensor.h).
robocal_add_plugin(structured_light
  SOURCES structured_light_plugin.cc structured_light_sensor.cc
  LIBRARIES nlohmann_json::nlohmann_json)
