// The correlation matrix of the estimated parameters as a heat map:
//   rho_ij = C_xx(i, j) / sqrt(C_xx(i, i) C_xx(j, j))   (result.json "correlation")
// blue -1, white 0, red +1; every off-diagonal |rho| > 0.9 is written in its
// cell; a colour bar is the legend.
#pragma once

#include <string>

#include <nlohmann/json_fwd.hpp>

#include "report_input.h"
#include "robocal/status.h"
#include "colours.h"

namespace robocal::report {

constexpr double kStrongCorrelation = 0.9;

// Diverging colour of rho in [-1, 1]: (-1) blue (33, 102, 172), 0 white, (+1)
// red (178, 24, 43), linear in between.
Rgb CorrelationColour(double rho);

Status RenderCorrelationHeatmap(const ReportInput& input, const std::string& png_path,
                                nlohmann::json* summary);

}  // namespace robocal::report
