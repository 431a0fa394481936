# Kalibr-style AprilGrid: 6 x 6 tag36h11 tags (ids 0..35), 88 mm black squares,
# gaps of 0.3 x 88 = 26.4 mm with black squares at the gap crossings.
# Board frame: origin at the outer corner of tag 0, x along the columns,
# y along the rows (docs/targets-apriltag.md).
target_type: 'aprilgrid'
tagCols: 6          # number of tags along x
tagRows: 6          # number of tags along y
tagSize: 0.088      # size of a tag's black square [m]
tagSpacing: 0.3     # gap between tags / tagSize
