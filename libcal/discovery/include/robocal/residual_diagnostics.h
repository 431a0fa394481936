// Residual diagnostics of a fit (docs/discovery.md "Residual diagnostics"):
// binned statistics of the residuals f(x^) - l along diagnostic variables,
// each bin with its count, mean and a 95 % confidence band:
//   radial:           signed radial component v . r^ vs radius from (u0, v0), px
//   image_x, image_y: dx vs column, dy vs row, px
//   capture_order:    RMS of |v| vs capture index (band from chi^2: RMS (1 +- 1.96 / sqrt(2 n)))
//   joint<i>_angle:   RMS of |v| vs the reading of joint i, rad
// Means have the band mean +- 1.96 sd / sqrt(n).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "robocal/calibration.h"

namespace robocal {

struct DiagnosticBin {
  double centre = 0.0;   // of the variable
  int count = 0;
  double value = 0.0;    // mean or RMS, px
  double lower = 0.0, upper = 0.0;  // 95 % band
};

struct ResidualDiagnostic {
  std::string variable;   // "radial", "image_x", "capture_order", "joint2_angle", ...
  std::string statistic;  // "mean" | "rms"
  std::string unit;       // of the variable
  std::vector<DiagnosticBin> bins;
};

// From a result of Calibrate() on `input` (residuals by capture and point id).
std::vector<ResidualDiagnostic> ResidualDiagnostics(const CalibrationProblemInput& input,
                                                    const CalibrationResult& result,
                                                    const Eigen::Vector2d& image_centre_px,
                                                    int bins = 8);

}  // namespace robocal
