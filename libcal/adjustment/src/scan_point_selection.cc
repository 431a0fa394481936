#include "robocal/scan_point_selection.h"

#include <algorithm>
#include <cmath>

namespace robocal {
namespace {

// 1 / Phi^-1(3/4): median |x| of a standard normal is 0.6745.
constexpr double kMadToSigma = 1.482602218505602;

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

}  // namespace

bool ScanPointSelection::IsValid(std::string* error) const {
  if (!(sigma_factor > 0.0) || !std::isfinite(sigma_factor)) {
    *error = "point selection: sigma_factor must be a positive number";
    return false;
  }
  if (!(min_scale_m > 0.0) || !std::isfinite(min_scale_m)) {
    *error = "point selection: min_scale_m must be a positive number";
    return false;
  }
  return true;
}

bool ParseScanPointRule(const std::string& text, ScanPointRule* rule) {
  if (text == "paper") {
    *rule = ScanPointRule::kKeep;
  } else if (text == "gaussian") {
    *rule = ScanPointRule::kGaussian;
  } else {
    return false;
  }
  return true;
}

const char* ScanPointRuleName(ScanPointRule rule) {
  return rule == ScanPointRule::kKeep ? "paper" : "gaussian";
}

double RobustScale(std::vector<double> values) {
  return kMadToSigma * MedianOfAbsolute(std::move(values));
}

std::vector<bool> WithinMedianFactor(const std::vector<double>& distances, double factor) {
  const double limit = factor * MedianOfAbsolute(distances);
  std::vector<bool> keep(distances.size());
  for (size_t k = 0; k < distances.size(); ++k) keep[k] = std::abs(distances[k]) <= limit;
  return keep;
}

std::vector<bool> WithinSigmaFactor(const std::vector<double>& whitened,
                                    const ScanPointSelection& selection, double* scale) {
  const double s = std::max(RobustScale(whitened), selection.min_scale_m);
  if (scale != nullptr) *scale = s;
  const double limit = selection.sigma_factor * s;
  std::vector<bool> keep(whitened.size());
  for (size_t k = 0; k < whitened.size(); ++k) keep[k] = std::abs(whitened[k]) <= limit;
  return keep;
}

}  // namespace robocal
