// Geometry and appearance of an AprilGrid (docs/targets-apriltag.md).
//
// Board frame w (as Kalibr): origin at the outer corner of tag 0's black
// square (bottom left of the printed board), x along the columns, y along the
// rows, z = x cross y out of the printed side (the camera looks along -z).
// Tag k sits in column k % tagCols and row k / tagCols (k = id - codeOffset),
// its black square is [c P, c P + S] x [r P, r P + S] with S = tagSize and
// pitch P = S (1 + tagSpacing). Control point id = 4 id + corner, corners
// counter-clockwise seen from +z:
//   0 = (cP, rP),  1 = (cP + S, rP),  2 = (cP + S, rP + S),  3 = (cP, rP + S).
// Black squares of side g = S tagSpacing fill every crossing of the gaps
// (Kalibr's printout): [cP - g, cP] x [rP - g, rP], c = 0..cols, r = 0..rows.
// The tag pattern is tag36h11 printed upright: bit row 0 of libapriltag's
// canonical image is at +y (the top of the printed tag).
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "aprilgrid_definition.h"
#include "robocal/target_model.h"

namespace robocal::apriltag_board {

class AprilGridLayout {
 public:
  explicit AprilGridLayout(const AprilGridDefinition& definition);

  const AprilGridDefinition& Definition() const { return def_; }
  const std::vector<ControlPoint>& ControlPoints() const { return points_; }
  // [x0, x1, y0, y1]: the grid with its corner squares plus plateMargin.
  Eigen::Vector4d PlateExtent() const { return extent_; }

  // 0 black, 1 white, -1 outside the plate.
  double Reflectance(double x, double y) const;

  // Corner `corner` (0..3) of the tag with board index k (0..NumTags-1).
  Eigen::Vector3d TagCorner(int k, int corner) const;
  // Board index of a decoded tag id, or -1 when the id is not on this board.
  int BoardIndex(int tag_id) const;

  // Cells across the black square (8 for tag36h11).
  int CellsAcross() const { return cells_; }

 private:
  AprilGridDefinition def_;
  int cells_ = 0;                        // width_at_border of the family
  std::vector<std::uint8_t> cell_white_;  // NumTags * cells^2, row 0 = top (+y)
  std::vector<ControlPoint> points_;
  Eigen::Vector4d extent_;
};

}  // namespace robocal::apriltag_board
