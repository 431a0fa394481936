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

// max |v| over all residuals (0 for none).
double MaxResidualPx(const std::vector<ResidualRow>& residuals);

}  // namespace robocal::report
