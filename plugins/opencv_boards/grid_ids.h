// Board ids for the ordered grids OpenCV returns (findChessboardCornersSB,
// findCirclesGrid): their row-major order starts at any corner of the board
// and may run mirrored, so it is not an id (docs/targets-opencv.md "Ids").
//
// Each labelling of the found grid by a symmetry of the cols x rows index
// grid (flips, and transposes when cols == rows) is a candidate; kept are
// those that
//   1. keep the handedness of the printed side: the homography H_i_w from the
//      board plane to the image has det(dH/d(x_w, y_w)) > 0 (camera at z_w < 0
//      sees +x_w right, +y_w down);
//   2. fit the board geometry: RMS of p_i - H_i_w(p_w) within 2 x the best + 0.1 px
//      (asymmetric circle grids: a wrong labelling does not fit); when even
//      the best is above max(1 px, 0.15 x the median distance to the nearest
//      point), OpenCV's order is no grid order and nothing is labelled;
//   3. chessboards: agree best with the colours (square (i, j) black iff
//      i + j even, sampled at the centres of the inner squares).
// A tie left after that (a board whose print is symmetric under 180 deg:
// symmetric circle grids, chessboards with an even number of squares in all)
// goes to the labelling whose +x_w points most to the image's right; the
// detection message says so.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "board_layout.h"
#include "robocal/target_model.h"

namespace robocal::opencv_boards {

// `found`: cols x rows image points in OpenCV's row-major order; `gray`: the
// image (for the chessboard colours). Returns the points with board ids,
// sorted by id; *note gets a remark for the message (empty when the print
// decided), *error why no labelling fits (then the result is empty).
std::vector<ImagePoint> AssignGridIds(const BoardLayout& layout, const std::vector<cv::Point2f>& found,
                                      const cv::Mat& gray, std::string* note, std::string* error);

}  // namespace robocal::opencv_boards
