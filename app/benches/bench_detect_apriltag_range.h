// The range part of `robocal bench detect --part apriltag`
// (docs/targets-apriltag.md "Bench: tags at the edge of their range"):
// robocal's apriltag_board detector beside OpenCV's ArUco detector
// (cv::aruco::detectMarkers, DICT_APRILTAG_36h11) on the same rendered
// 10 x 8 AprilGrids, per tag-size band.
#pragma once

#include <string>

namespace robocal::cli {

// Prints the table and writes <out_dir>/bench_detect_apriltag_range.csv and
// .json. `quick`: a few images (a smoke run).
void RunAprilTagRangeBench(const std::string& out_dir, bool quick);

}  // namespace robocal::cli
