# apriltag_board: AprilGrid target (Kalibr format), detection with libapriltag.
find_package(apriltag CONFIG REQUIRED)

set(APRILTAG_BOARD_SOURCES
  aprilgrid_definition.cc
  aprilgrid_layout.cc
  tag_corner_refinement.cc
  board_consistency.cc
  apriltag_board_target.cc
  apriltag_board_plugin.cc
)
robocal_add_plugin(apriltag_board SOURCES ${APRILTAG_BOARD_SOURCES}
  LIBRARIES apriltag::apriltag nlohmann_json::nlohmann_json)
