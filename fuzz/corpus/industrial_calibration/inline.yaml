data:
  - pose: poses/0.yaml
    image: images/0.png
  - pose: poses/0.yaml
    image: images/0.png

intrinsics:
  fx: 1540.0
  fy: 1540.0
  cx: 160.0
  cy: 120.0
camera_mount_to_camera_guess:
  x: 0
  y: 0
  z: 0.1
  qx: 0
  qy: 0
  qz: 0
  qw: 1
target_mount_to_target_guess:
  x: 0.5
  y: 0
  z: 0
  qx: 0
  qy: 0
  qz: 0.7071067811865476
  qw: 0.7071067811865476
target_finder:
  type: ModifiedCircleGridTargetFinder
  rows: 7
  cols: 9
  spacing: 0.03
  circle_detector_params:
    minThreshold: 20
    maxThreshold: 220
    filterByColor: true
homography_threshold: 2.0
static_camera: false
