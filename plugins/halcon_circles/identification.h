// Identification of image marks with plate marks (docs/targets.md
// "Identification"): seeds from a finder pattern (hexagonal plate) or from the
// origin dot (rect grid), then growth over the lattice with local affine
// predictions, then a local-homography check of every assigned mark.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "circle_target.h"
#include "mark_extraction.h"

namespace robocal::circles {

struct Identification {
  bool ok = false;
  std::string message;                    // why not, or a summary
  std::vector<std::pair<int, int>> marks; // (index into the image marks, control-point id)
};

// Seeds: image mark index -> lattice coordinates (a, b).
using Seeds = std::vector<std::pair<int, Eigen::Vector2i>>;

struct Growth {
  std::vector<std::pair<int, Eigen::Vector2i>> assigned;  // mark index, (a, b)
  int conflicts = 0;  // marks found where the plate has none, or claimed twice
  int hole_mismatches = 0;
  int rejected_by_check = 0;
  double homography_rms_px = 0.0;  // global plane-to-image homography, for the message
};

// Element n/2 of the sorted values (the upper median for even n); 0 when
// empty.
double Median(std::vector<double> values);

// The image centres of the marks, in order, and the cell size of the
// MarkIndex over them that every identification uses:
//   cell = 4 * max(1, median of the ellipses' semi-major axes a) px.
std::vector<Eigen::Vector2d> MarkCentres(const std::vector<ImageMark>& marks);
double MarkIndexCellSize(const std::vector<ImageMark>& marks);

// Grows the assignment from the seeds over the plate's lattice; with `check`,
// also tests every assigned mark against a local homography (slower: done
// only for the chosen hypothesis).
Growth GrowLattice(const CirclePlate& plate, const std::vector<ImageMark>& marks, const Seeds& seeds,
                   bool check);

Identification IdentifyHexagonal(const CirclePlate& plate, const std::vector<ImageMark>& marks);
// The origin dot among the complete marks; without one, the border path of
// rect_grid_border.h (the origin dot cut by the border or outside the image).
Identification IdentifyRectGrid(const CirclePlate& plate, const std::vector<ImageMark>& marks,
                                const std::vector<BorderRegion>& border_regions, int image_width,
                                int image_height);

}  // namespace robocal::circles
