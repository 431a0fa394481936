# Small AprilGrid for close-range cameras: 4 x 3 tag36h11 tags (ids 0..11),
# 24 mm black squares, gaps of 0.25 x 24 = 6 mm.
target_type: 'aprilgrid'
tagCols: 4
tagRows: 3
tagSize: 0.024
tagSpacing: 0.25
plateMargin: 0.012  # white border around the grid [m]
