// Gross-error check of decoded tags against the board's geometry
// (docs/targets-apriltag.md, "Detection", step 4).
//
// A tag id that decodes correctly can still be wrong for this board: a tag
// of another board with ids in our range, a misprint, a reflection. The
// board is planar, so the image of its plane is, locally, a homography
//   x_i ~ H_k [x_w, y_w, 1]^T,
// and the four corners of one tag k determine H_k exactly. A tag i is
// supported by a neighbour j (board distance <= 2 pitches) when H_j predicts
// every corner of i within `tolerance_cells` cells of i's own cell size
// (edge / cells_across); lens distortion and the extrapolation over two
// pitches stay far below that, while a tag in the wrong place is at least
// one pitch (> 8 cells) off. A tag is kept when a strict majority of its
// found neighbours supports it; a tag with no found neighbour is checked the
// same way against its nearest 3 found tags. A single tag on its own is kept
// (nothing contradicts it).
#pragma once

#include <array>
#include <map>
#include <vector>

#include <Eigen/Core>

#include "aprilgrid_layout.h"

namespace robocal::apriltag_board {

struct ConsistencyOptions {
  double tolerance_cells = 2.0;
  double neighbour_pitches = 2.0;
};

// `tags`: board index -> image corners in the board's corner order (0..3,
// aprilgrid_layout.h). Returns the board indices that contradict the others.
std::vector<int> TagsContradictingTheBoard(const AprilGridLayout& layout,
                                           const std::map<int, std::array<Eigen::Vector2d, 4>>& tags,
                                           const ConsistencyOptions& options = ConsistencyOptions());

// The least-squares homography H (3 x 3, H(2,2) = 1) with
// uv_i ~ H [x_i, y_i, 1]^T through >= 4 pairs (xy on the board, uv in the
// image); false when degenerate (fewer than 4 pairs, collinear points).
bool FitHomography(const std::vector<Eigen::Vector2d>& xy, const std::vector<Eigen::Vector2d>& uv,
                   Eigen::Matrix3d* H);

}  // namespace robocal::apriltag_board
