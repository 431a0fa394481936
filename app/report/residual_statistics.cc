#include "residual_statistics.h"

#include <algorithm>
#include <cmath>
#include <map>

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

double MaxResidualPx(const std::vector<ResidualRow>& residuals) {
  double max_norm = 0.0;
  for (const ResidualRow& row : residuals) max_norm = std::max(max_norm, row.v_px.norm());
  return max_norm;
}

}  // namespace robocal::report
