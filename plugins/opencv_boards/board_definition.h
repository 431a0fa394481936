// The definition of an OpenCV-style calibration board (docs/targets-opencv.md):
// chessboard, ChArUco board, symmetric or asymmetric circle grid, read from
// the files users already have. One text, three spellings:
//
//   Kalibr target YAML       target_type: checkerboard | circlegrid
//                            (targetCols, targetRows, rowSpacingMeters,
//                            colSpacingMeters / spacingMeters, asymmetricGrid;
//                            circle grids also circleDiameterMeters);
//                            aprilgrid is refused with a pointer to the
//                            apriltag_board plugin, which reads it.
//   ROS-Industrial           target_finder: {type: CharucoGridTargetFinder,
//                            rows, cols, chessboard_dim, aruco_marker_dim,
//                            dictionary}  (industrial_calibration's cal_data.yaml)
//   OpenCV parameters        pattern: chessboard | charuco | circles | acircles,
//                            board_width, board_height, square_size,
//                            marker_size, dictionary, circle_diameter
//                            (the names of OpenCV's calibration sample)
//
// JSON or YAML (JSON is read as YAML). Lengths in metres as in those tools.
// Optional everywhere: plugin (must be "opencv_boards"), name, description,
// polarity (circle grids: "dark" | "light" | "either", default either),
// margin (white border around the pattern [m], default one square/spacing).
#pragma once

#include <string>

#include "robocal/status.h"

namespace robocal::opencv_boards {

enum class BoardType { kChessboard, kCharuco, kSymmetricCircles, kAsymmetricCircles };
enum class Polarity { kDark, kLight, kEither };

struct BoardDefinition {
  BoardType type = BoardType::kChessboard;
  std::string name;
  // Chessboard: inner corners per row (cols) and per column (rows).
  // ChArUco: squares along x (cols) and y (rows).
  // Circle grids: circles per row (cols) and rows, as OpenCV's patternSize.
  int cols = 0;
  int rows = 0;
  // Chessboard: square edge along x / along y; ChArUco: square edge (both);
  // symmetric circles: distance of neighbouring circles (both); asymmetric
  // circles: OpenCV's squareSize, the distance of the rows (circles of a row
  // are 2 pitch apart, rows shifted by one pitch) [m].
  double pitch_x = 0.0;
  double pitch_y = 0.0;
  double marker_size = 0.0;     // ChArUco marker edge [m]
  int dictionary = 0;           // cv::aruco::PREDEFINED_DICTIONARY_NAME
  double circle_diameter = 0.0; // circle grids [m]
  Polarity polarity = Polarity::kEither;
  double margin = 0.0;          // white border around the pattern [m]

  bool IsCircleGrid() const {
    return type == BoardType::kSymmetricCircles || type == BoardType::kAsymmetricCircles;
  }
  // Control points: inner corners (chessboard, ChArUco) or circles.
  int NumPoints() const {
    return type == BoardType::kCharuco ? (cols - 1) * (rows - 1) : cols * rows;
  }
};

// Parses the definition text; `source` (the file name) prefixes errors,
// which name the field and what was expected, e.g.
// "checkerboard.yaml: targetCols: expected an integer >= 2, got 'six'".
StatusOr<BoardDefinition> ParseBoardDefinition(const std::string& text, const std::string& source);

// "chessboard", "charuco", "circles", "acircles".
const char* BoardTypeName(BoardType type);

}  // namespace robocal::opencv_boards
