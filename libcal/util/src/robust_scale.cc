#include "robocal/robust_scale.h"

#include <algorithm>
#include <cmath>

namespace robocal {

double MedianOfAbsolute(std::vector<double> values) {
  if (values.empty()) return 0.0;
  for (double& value : values) value = std::abs(value);
  const size_t middle = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + static_cast<long>(middle), values.end());
  const double upper = values[middle];
  if (values.size() % 2 == 1) return upper;
  const double lower = *std::max_element(values.begin(), values.begin() + static_cast<long>(middle));
  return 0.5 * (lower + upper);
}

double RobustScale(std::vector<double> values) {
  return kMadToSigma * MedianOfAbsolute(std::move(values));
}

double WindowedRobustScale(std::vector<double> values, double window_sigmas) {
  for (double& value : values) value = std::abs(value);
  double scale = RobustScale(values);
  std::vector<double> inside;
  for (int iteration = 0; iteration < 20 && scale > 0.0; ++iteration) {
    const double window = window_sigmas * scale;
    inside.clear();
    for (const double value : values) {
      if (value <= window) inside.push_back(value);
    }
    const double next = RobustScale(inside);
    if (next == scale) break;
    scale = next;
  }
  return scale;
}

}  // namespace robocal
