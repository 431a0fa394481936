// Geometry and appearance of an OpenCV-style board (docs/targets-opencv.md).
//
// Board frame w (OpenCV's object points): x along the columns, y along the
// rows, z = x cross y into the print; a camera on the printed side (z_w < 0,
// PrintedSide -1) sees +x to the right and +y down. Control points:
//   chessboard:  id = r cols + c  at (c pitch_x, r pitch_y, 0), the inner
//                corners; outer square (0, 0) at the upper left is black,
//                square (i, j) black iff i + j is even (i = 0..cols, j = 0..rows);
//   ChArUco:     OpenCV's ids and chessboardCorners ((c + 1) s, (r + 1) s, 0),
//                id = r (cols - 1) + c; square (i, j) (i = 0..cols-1) black iff
//                i + j is even, the others carry markers 0, 1, ... row by row;
//   circles:     id = r cols + c  at (c pitch, r pitch, 0);
//   acircles:    id = r cols + c  at ((2 c + r mod 2) pitch, r pitch, 0);
//                circles carry their radius (circle-centre bias, Section 5.6).
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "board_definition.h"
#include "robocal/target_model.h"

namespace robocal::opencv_boards {

class BoardLayout {
 public:
  explicit BoardLayout(const BoardDefinition& definition);

  const BoardDefinition& Definition() const { return def_; }
  const std::vector<ControlPoint>& ControlPoints() const { return points_; }
  // [x0, x1, y0, y1]: the pattern plus the margin.
  Eigen::Vector4d PlateExtent() const { return extent_; }
  // 0 black, 1 white, -1 outside the plate (circle grids with polarity
  // "light": light circles on a dark plate, else dark on light).
  double Reflectance(double x, double y) const;

  // Board grid position (column, row) of a control point id.
  Eigen::Vector2i GridOf(int id) const;

 private:
  double ChessboardReflectance(double x, double y) const;
  double CharucoReflectance(double x, double y) const;
  double CirclesReflectance(double x, double y) const;

  BoardDefinition def_;
  std::vector<ControlPoint> points_;
  Eigen::Vector4d extent_ = Eigen::Vector4d::Zero();
  // ChArUco: marker cells of each white square, (n + 2)^2 per square with the
  // black border, row 0 at -y; indexed by square j cols + i (empty for black).
  int marker_cells_ = 0;
  std::vector<std::vector<std::uint8_t>> square_cells_;
};

}  // namespace robocal::opencv_boards
