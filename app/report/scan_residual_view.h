// The scans coloured by their signed point-to-plane residual (3D sensors,
// docs/report.md "3D sensors"): the points of every scan in the object frame
// w, p_w = T_b_w,l^-1 T_b_t(q_j, Delta) T_s_t^-1 g(m, i), each coloured by
//   d = n_w . p_w - offset   (eq. 28; the nearest face the conditions use)
// on a diverging scale, blue -d_max, white 0, red +d_max, with a colour bar
// in mm; the CAD object drawn light grey behind them, seen from the mean
// direction of the sensors. Points on one side of a face all red or all blue
// point at a pose or kinematic error, noise gives speckle.
#pragma once

#include <string>

#include <nlohmann/json_fwd.hpp>

#include "report_input.h"
#include "robocal/status.h"
#include "colours.h"

namespace robocal::report {

// The colour scale's end d_max (m): 3 RMS of the residuals, at least 0.1 mm.
double ResidualColourRange(const std::vector<ScanResidualPoint>& points);

// Colour of d on the scale [-range, range]: CorrelationColour(d / range).
Rgb ResidualColour(double distance_m, double range_m);

Status RenderScanResiduals(const ReportInput& input, const std::string& png_path,
                           nlohmann::json* summary);

}  // namespace robocal::report
