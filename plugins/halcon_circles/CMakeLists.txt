# The halcon_circles target plugin (docs/targets.md): plate geometry, mark
# extraction with subpixel edges, identification over the lattice.
robocal_add_plugin(halcon_circles
  SOURCES
    halcon_circles_plugin.cc
    circle_target.cc
    mark_extraction.cc
    mark_index.cc
    lattice_growth.cc
    hexagonal_identification.cc
    rect_grid_identification.cc
    rect_grid_border.cc
  LIBRARIES ${OpenCV_LIBS} nlohmann_json::nlohmann_json)
