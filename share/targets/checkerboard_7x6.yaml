# Kalibr checkerboard target: 7 x 6 inner corners (8 x 7 squares of 30 mm),
# read by the opencv_boards plugin (docs/targets-opencv.md). Board frame:
# origin at the first inner corner, x along the 7 columns, y along the rows.
target_type: 'checkerboard'
targetCols: 7               # inner corners along x
targetRows: 6               # inner corners along y
rowSpacingMeters: 0.03      # square edge along y [m]
colSpacingMeters: 0.03      # square edge along x [m]
