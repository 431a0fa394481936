# The ChArUco board of ROS-Industrial's industrial_calibration test set, in
# its cal_data.yaml form (target_finder): 5 x 7 squares of 36.195 mm,
# DICT_6X6_250 markers of 18.256 mm (docs/targets-opencv.md).
target_finder:
  type: CharucoGridTargetFinder
  rows: 7
  cols: 5
  chessboard_dim: 0.036195
  aruco_marker_dim: 0.018256
  dictionary: 10  # DICT_6X6_250
