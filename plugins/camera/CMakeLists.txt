robocal_add_plugin(camera SOURCES camera_plugin.cc)
