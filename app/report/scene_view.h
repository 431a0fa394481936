// The robot cell in 3D (paper Figs. 13, 16): the robot drawn from its
// forward kinematics at one capture pose (links between successive joint
// frames T_b_i, joint axes z_{i-1} as short cylinders), the flange frame
// T_b_t and sensor frame T_b_s = T_b_t * T_s_t^-1 of that capture, a camera
// frustum at every capture pose (coloured by station), and the calibration
// object at every calibrated station pose (p_b = T_b_w,l * p_w).
#pragma once

#include <string>

#include <nlohmann/json_fwd.hpp>

#include "report_input.h"
#include "robocal/status.h"

namespace robocal::report {

// Perspective view from the front right, above, framing the whole cell.
Status RenderScene(const ReportInput& input, const std::string& png_path, nlohmann::json* summary);

// The same cell seen from above (z of b towards the viewer, x right).
Status RenderSceneTop(const ReportInput& input, const std::string& png_path,
                      nlohmann::json* summary);

}  // namespace robocal::report
