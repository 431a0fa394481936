// The AprilTag board part of `robocal bench detect` (docs/targets-apriltag.md
// "Bench"): corner accuracy over tilt and tag size, beside OpenCV's
// cornerSubPix on the same images, and detection speed.
#pragma once

#include <string>

namespace robocal::cli {

// Prints the tables and writes <out_dir>/bench_detect_apriltag.csv and .json.
// `quick`: 2 tilts, 1 tag size, 1 view (a smoke run of a few seconds).
void RunAprilTagBench(const std::string& out_dir, bool quick);

}  // namespace robocal::cli
