// AprilGrid geometry and tag36h11 pattern (conventions in aprilgrid_layout.h).
#include "aprilgrid_layout.h"

#include <algorithm>
#include <cmath>

#include <apriltag/tag36h11.h>

#include "robocal/status.h"

namespace robocal::apriltag_board {

AprilGridLayout::AprilGridLayout(const AprilGridDefinition& definition) : def_(definition) {
  apriltag_family_t* family = tag36h11_create();
  ROBOCAL_CHECK(family != nullptr, "tag36h11_create failed");
  ROBOCAL_CHECK(!family->reversed_border, "tag36h11 has a black outer border");
  ROBOCAL_CHECK(def_.code_offset + def_.NumTags() <= static_cast<int>(family->ncodes),
                "more tags than tag36h11 codes (the parser checks this)");
  cells_ = family->width_at_border;
  // Cells inside the black border default to black, as in libapriltag's
  // apriltag_to_image; a set code bit (MSB = bit 0) paints its cell white.
  cell_white_.assign(static_cast<size_t>(def_.NumTags()) * cells_ * cells_, 0);
  for (int k = 0; k < def_.NumTags(); ++k) {
    const std::uint64_t code = family->codes[def_.code_offset + k];
    std::uint8_t* cells = &cell_white_[static_cast<size_t>(k) * cells_ * cells_];
    for (std::uint32_t i = 0; i < family->nbits; ++i) {
      if (code & (std::uint64_t{1} << (family->nbits - i - 1)))
        cells[family->bit_y[i] * cells_ + family->bit_x[i]] = 1;
    }
  }
  tag36h11_destroy(family);

  for (int k = 0; k < def_.NumTags(); ++k) {
    for (int corner = 0; corner < 4; ++corner) {
      ControlPoint p;
      p.id = 4 * (k + def_.code_offset) + corner;
      p.p_w = TagCorner(k, corner);
      points_.push_back(p);
    }
  }
  const double g = def_.Gap(), m = def_.plate_margin, P = def_.Pitch();
  extent_ << -g - m, def_.tag_cols * P + m, -g - m, def_.tag_rows * P + m;
}

Eigen::Vector3d AprilGridLayout::TagCorner(int k, int corner) const {
  ROBOCAL_CHECK(k >= 0 && k < def_.NumTags() && corner >= 0 && corner < 4,
                "tag " << k << " corner " << corner);
  const double P = def_.Pitch(), S = def_.tag_size;
  const double x0 = (k % def_.tag_cols) * P, y0 = (k / def_.tag_cols) * P;
  const double dx = (corner == 1 || corner == 2) ? S : 0.0;
  const double dy = (corner >= 2) ? S : 0.0;
  return Eigen::Vector3d(x0 + dx, y0 + dy, 0.0);
}

int AprilGridLayout::BoardIndex(int tag_id) const {
  const int k = tag_id - def_.code_offset;
  return (k >= 0 && k < def_.NumTags()) ? k : -1;
}

double AprilGridLayout::Reflectance(double x, double y) const {
  if (!(x >= extent_[0] && x < extent_[1] && y >= extent_[2] && y < extent_[3])) return -1.0;
  const double P = def_.Pitch(), S = def_.tag_size, g = def_.Gap();
  // Cell of the pitch lattice whose tag square starts at (c P, r P); the gap
  // before it, [c P - g, c P), belongs to the same cell.
  const int c = static_cast<int>(std::floor((x + g) / P));
  const int r = static_cast<int>(std::floor((y + g) / P));
  const double lx = x - c * P, ly = y - r * P;  // in [-g, S)
  const bool in_grid_x = c >= 0 && c <= def_.tag_cols;
  const bool in_grid_y = r >= 0 && r <= def_.tag_rows;
  if (lx < 0.0 && ly < 0.0) return (in_grid_x && in_grid_y) ? 0.0 : 1.0;  // corner square
  if (lx < 0.0 || ly < 0.0 || c >= def_.tag_cols || r >= def_.tag_rows || c < 0 || r < 0) return 1.0;
  // Inside the black square of tag (c, r): cell (u, v), v counted from the top (+y).
  const double cell = S / cells_;
  const int u = std::min(cells_ - 1, static_cast<int>(lx / cell));
  const int v = std::min(cells_ - 1, static_cast<int>((S - ly) / cell));
  const int k = r * def_.tag_cols + c;
  return cell_white_[(static_cast<size_t>(k) * cells_ + v) * cells_ + u] ? 1.0 : 0.0;
}

}  // namespace robocal::apriltag_board
