// Nominal vs calibrated model on the evaluation poses (paper Section 7.1,
// evaluation.json of `robocal evaluate`): E_RMS [px], E_T [mm], E_R [deg],
// one panel each, a grey bar for the nominal and a green one for the
// calibrated model.
#pragma once

#include <string>

#include <nlohmann/json_fwd.hpp>

#include "report_input.h"
#include "robocal/status.h"

namespace robocal::report {

Status RenderEvaluationBars(const ReportInput& input, const std::string& png_path,
                            nlohmann::json* summary);

}  // namespace robocal::report
