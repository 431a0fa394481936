// The OpenCV-board part of `robocal bench detect` (docs/targets-opencv.md
// "Bench"): chessboard, ChArUco and circle grids detected by the
// opencv_boards plugin beside plain OpenCV on the same rendered images.
#pragma once

#include <string>

namespace robocal::cli {

// Prints the tables and writes <out_dir>/bench_detect_boards.csv and .json.
// `quick`: 2 tilts, 1 size, 1 noise level, 1 view.
void RunBoardBench(const std::string& out_dir, bool quick);

}  // namespace robocal::cli
