// Estimate-versus-truth figures the adjustment tests share (Gauss-Markov in
// test_calibration.cc, Gauss-Helmert in test_scan_calibration.cc and the
// statistics tests).
#pragma once

#include <map>
#include <string>

#include "robocal/calibration.h"
#include "robocal/system_state.h"

namespace robocal::testing {

// Largest |estimate - truth| over the estimated parameters (SI); *worst
// gets the parameter's name.
double MaxParameterError(const CalibrationResult& result, const SystemState& truth,
                         std::string* worst);

// Sums over many seeds, per estimated parameter, of the squared actual error
// and of the reported variance, for RMS(error) / RMS(sigma).
struct ParameterErrorSums {
  std::map<std::string, double> error_square;
  std::map<std::string, double> variance;

  void Add(const CalibrationResult& result, const SystemState& truth);
  // sqrt(sum error^2 / sum sigma^2) of one parameter.
  double Ratio(const std::string& name) const;
};

}  // namespace robocal::testing
