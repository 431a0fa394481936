#include "parameter_errors.h"

#include <cmath>

namespace robocal::testing {

double MaxParameterError(const CalibrationResult& result, const SystemState& truth,
                         std::string* worst) {
  double largest = 0.0;
  for (const ParameterEstimate& p : result.parameters) {
    if (!p.estimated) continue;
    const double error = std::abs(p.value - GetNamedValue(p.name, truth).value());
    if (error > largest) {
      largest = error;
      *worst = p.name;
    }
  }
  return largest;
}

void ParameterErrorSums::Add(const CalibrationResult& result, const SystemState& truth) {
  for (const ParameterEstimate& p : result.parameters) {
    if (!p.estimated) continue;
    const double error = p.value - GetNamedValue(p.name, truth).value();
    error_square[p.name] += error * error;
    variance[p.name] += p.std * p.std;
  }
}

double ParameterErrorSums::Ratio(const std::string& name) const {
  return std::sqrt(error_square.at(name) / variance.at(name));
}

}  // namespace robocal::testing
