// The calibration report (docs/report.md): PNG figures rendered offscreen
// with VTK (no Qt, no window; an own Xvfb when no X display is reachable), a
// report.json that summarises the result and lists the figures, and
// index.html, one page with the key numbers, the parameter table, warnings
// and every figure with its caption (report_html.h).
//
//   scene.png                 the robot cell in 3D (robot, frames, frusta, objects)
//   scene_top.png             the same cell from above
//   residuals_per_image.png   RMS residual of every image (bar chart)
//   residual_vectors.png      residual vectors at their observed image positions
//   residual_field.png        mean residual vector per image cell
//   residual_field_station<l>.png   the same per station (two or more stations)
//   radial_profile.png        radial / tangential residual vs distance from the centre
//   joint_residuals.png       residuals vs each joint reading, one panel per joint
//   correlation.png           correlation matrix of the estimates, |rho| > 0.9 labelled
//   evaluation.png            nominal vs calibrated E_RMS, E_T, E_R (with an evaluation)
//   report.json, index.html
//
// A figure whose data is missing (e.g. no residuals) is skipped and the
// reason recorded in report.json "notes".
#pragma once

#include <string>
#include <vector>

#include "report_input.h"
#include "robocal/status.h"

namespace robocal::report {

// Every file RenderReport may write for `input` (for the output checks of
// the CLI), report.json and index.html included.
std::vector<std::string> ReportOutputFiles(const ReportInput& input);

Status RenderReport(const ReportInput& input, const std::string& out_dir);

}  // namespace robocal::report
