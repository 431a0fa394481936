# opencv_boards: chessboard, ChArUco and circle-grid targets (docs/targets-opencv.md),
# found with OpenCV (calib3d, aruco of libopencv-contrib-dev); definitions read with yaml-cpp.
robocal_add_plugin(opencv_boards
  SOURCES
    board_definition.cc
    board_layout.cc
    grid_ids.cc
    chessboard_detection.cc
    charuco_detection.cc
    circle_grid_detection.cc
    opencv_boards_plugin.cc
  LIBRARIES ${OpenCV_LIBS} opencv_aruco yaml-cpp)
