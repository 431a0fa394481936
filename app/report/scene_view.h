// The 3D scene of a calibration: the robot base frame b, each object
// placement (its frame w_l, plate outline and control points, p_b = T_b_w,l * p_w)
// and a camera frustum at every capture pose (p_b = T_b_s * p_s).
#pragma once

#include <string>

#include <nlohmann/json_fwd.hpp>

#include "report_input.h"
#include "robocal/status.h"

namespace robocal::report {

// Renders the scene to `png_path`; `summary` receives what was drawn.
Status RenderScene(const ReportInput& input, const std::string& png_path, nlohmann::json* summary);

}  // namespace robocal::report
