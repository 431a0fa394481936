// Residual profiles as charts (residual_profiles.h): the residuals against
// each joint angle, one panel per joint, and against the distance from the
// image centre (radial and tangential component). Each panel: binned mean
// (line) with a band of +-2 standard errors of the mean, axes with units, legend.
#pragma once

#include <string>

#include <nlohmann/json_fwd.hpp>

#include "report_input.h"
#include "robocal/status.h"

namespace robocal::report {

Status RenderJointResiduals(const ReportInput& input, const std::string& png_path,
                            nlohmann::json* summary);

Status RenderRadialProfile(const ReportInput& input, const std::string& png_path,
                           nlohmann::json* summary);

}  // namespace robocal::report
