#include "residual_statistics.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "robocal/status.h"

namespace robocal::report {

std::vector<ImageRms> PerImageRms(const std::vector<ResidualRow>& residuals) {
  std::map<int, ImageRms> by_capture;
  for (const ResidualRow& row : residuals) {
    ImageRms& image = by_capture[row.capture];
    image.capture = row.capture;
    image.station = row.station;
    image.points += 1;
    image.rms_px += row.v_px.squaredNorm();  // sum of squares until the end
  }
  std::vector<ImageRms> images;
  for (auto& [capture, image] : by_capture) {
    image.rms_px = std::sqrt(image.rms_px / image.points);
    images.push_back(image);
  }
  return images;
}

std::vector<ResidualCell> BinResiduals(const std::vector<ResidualRow>& residuals, double width,
                                       double height, int columns) {
  ROBOCAL_CHECK(columns > 0 && width > 0.0 && height > 0.0,
                "columns " << columns << ", image " << width << " x " << height);
  const double cell_size = width / columns;
  const int rows = static_cast<int>(std::ceil(height / cell_size));
  std::vector<ResidualCell> grid(static_cast<size_t>(rows * columns));
  for (const ResidualRow& row : residuals) {
    if (!row.p_px) continue;
    const int column = static_cast<int>(std::floor((row.p_px->x() + 0.5) / cell_size));
    const int line = static_cast<int>(std::floor((row.p_px->y() + 0.5) / cell_size));
    if (column < 0 || column >= columns || line < 0 || line >= rows) continue;
    ResidualCell& cell = grid[static_cast<size_t>(line * columns + column)];
    cell.mean_v_px += row.v_px;  // sum until the end
    cell.points += 1;
  }
  std::vector<ResidualCell> cells;
  for (int line = 0; line < rows; ++line) {
    for (int column = 0; column < columns; ++column) {
      ResidualCell cell = grid[static_cast<size_t>(line * columns + column)];
      if (cell.points < kMinPointsPerCell) continue;
      cell.mean_v_px /= cell.points;
      cell.centre_px =
          Eigen::Vector2d((column + 0.5) * cell_size - 0.5, (line + 0.5) * cell_size - 0.5);
      cells.push_back(cell);
    }
  }
  return cells;
}

double MaxResidualPx(const std::vector<ResidualRow>& residuals) {
  double max_norm = 0.0;
  for (const ResidualRow& row : residuals) max_norm = std::max(max_norm, row.v_px.norm());
  return max_norm;
}

}  // namespace robocal::report
