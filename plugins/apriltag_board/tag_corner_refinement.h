// Sub-pixel refinement of a tag's four outer corners by fitting its black
// square's edges (docs/targets-apriltag.md, "Corner refinement").
//
// For each edge, at samples every ~1 px along its middle part, the grey
// profile u(t) across the edge is read with bilinear interpolation and
// normalised by the local dark level (half a cell inside, in the black
// border) and light level (one cell outside, in the white gap); "cell" here
// is the cell's extent across the edge (differs from the one along it on a
// foreshortened tag). The samples stop a margin before each corner that grows
// with |cot| of the tag's image angle there, so that no sample reaches across
// the adjacent edge's line (into the diagonal corner square of an AprilGrid
// outside, or out of the black border inside). The edge point is where the
// areas balance, t_e = w - integral_{-w}^{w} u(t) dt: exact for a step
// blurred by any kernel narrower than the window, and, unlike the mid-level
// crossing of interpolated pixels, also for pixel-area sampling. A curve
//   t(s) = a + b s + c s^2   (s along, t across the current edge estimate)
// is fitted to the edge points with outlier rejection; the quadratic term
// absorbs lens distortion (a straight edge images as a conic-like curve). The
// corners are the intersections of adjacent edge curves (Newton from the
// straight-line intersection). Two passes: the second samples along the
// refined edges.
#pragma once

#include <array>
#include <optional>

#include <Eigen/Core>

#include "robocal/target_model.h"

namespace robocal::apriltag_board {

struct CornerRefinementOptions {
  int cells_across = 8;         // cells across the black square (tag36h11: 8)
  double gap_cells = 2.4;       // white gap outside the square, in cells
  bool quadratic_edges = true;  // false: straight-line edges
  int passes = 2;
};

// `corners` in libapriltag's order (counter-clockwise in the image). Returns
// nullopt when an edge has too few usable points (too small or too blurred),
// runs out of the image, a refined corner lies outside the image or moved
// more than max(3 px, half a cell) from `corners`; the caller then drops the
// tag (a corner is reported accurately or not at all).
std::optional<std::array<Eigen::Vector2d, 4>> RefineTagCorners(
    const GrayImage& image, const std::array<Eigen::Vector2d, 4>& corners,
    const CornerRefinementOptions& options);

}  // namespace robocal::apriltag_board
