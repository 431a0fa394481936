# Kalibr circle grid: 7 x 6 dark circles, 30 mm apart, 15 mm diameter
# (docs/targets-opencv.md). circleDiameterMeters is robocal's addition:
# Kalibr's file has no circle size, the circle-centre bias correction
# (paper Section 5.6) needs it.
target_type: 'circlegrid'
targetCols: 7
targetRows: 6
spacingMeters: 0.03
asymmetricGrid: False
circleDiameterMeters: 0.015
