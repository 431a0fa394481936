// Residual plots of a calibration: the RMS residual of every image as a bar
// chart, the residual vectors v = f(x^) - l drawn at their observed
// positions in image coordinates (x right, y down), magnified, and their
// mean per image cell.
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

// The mean residual per image cell (BinResiduals), magnified: shows
// systematic patterns that the noise of single residuals hides.
Status RenderResidualField(const ReportInput& input, const std::string& png_path,
                           nlohmann::json* summary);

// The same field for the residuals of one station only.
Status RenderStationResidualField(const ReportInput& input, int station,
                                  const std::string& png_path, nlohmann::json* summary);

}  // namespace robocal::report
