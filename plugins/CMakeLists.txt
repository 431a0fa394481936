# One shared library per plugin (docs/plugins.md).
add_subdirectory(camera)
add_subdirectory(structured_light)
add_subdirectory(halcon_circles)
add_subdirectory(apriltag_board)
add_subdirectory(cad_frustum)
add_subdirectory(opencv_boards)
