// Residual plots of a calibration: the RMS residual of every image as a bar
// chart, and the residual vectors v = f(x^) - l drawn at their observed
// positions in image coordinates (x right, y down), magnified.
#pragma once

#include <string>

#include <nlohmann/json_fwd.hpp>

#include "report_input.h"
#include "robocal/status.h"

namespace robocal::report {

Status RenderRmsPerImage(const ReportInput& input, const std::string& png_path,
                         nlohmann::json* summary);

Status RenderResidualVectors(const ReportInput& input, const std::string& png_path,
                             nlohmann::json* summary);

}  // namespace robocal::report
