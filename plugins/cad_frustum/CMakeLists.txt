robocal_add_plugin(cad_frustum
  SOURCES cad_frustum_plugin.cc cad_mesh.cc mesh_file.cc
  LIBRARIES nlohmann_json::nlohmann_json)
