// Per-image residual statistics for the report (no VTK here, so it is unit
// tested on its own).
#pragma once

#include <vector>

#include "report_input.h"

namespace robocal::report {

struct ImageRms {
  int capture = 0;
  int station = 0;
  int points = 0;
  double rms_px = 0.0;  // sqrt(sum |v|^2 / points)
};

// One entry per capture that has residuals, sorted by capture index.
std::vector<ImageRms> PerImageRms(const std::vector<ResidualRow>& residuals);

// The mean residual vector of the observations in one square cell of the
// image; systematic (unmodelled) effects show as a smooth field, noise
// averages out as 1 / sqrt(points).
struct ResidualCell {
  Eigen::Vector2d centre_px = Eigen::Vector2d::Zero();
  Eigen::Vector2d mean_v_px = Eigen::Vector2d::Zero();
  int points = 0;
};

constexpr int kMinPointsPerCell = 3;

// Bins the residuals with a known observed position into `columns` square
// cells across an image of width x height px; cells with fewer than
// kMinPointsPerCell points are left out. Row-major order, top row first.
std::vector<ResidualCell> BinResiduals(const std::vector<ResidualRow>& residuals, double width,
                                       double height, int columns);

// max |v| over all residuals (0 for none).
double MaxResidualPx(const std::vector<ResidualRow>& residuals);

}  // namespace robocal::report
