// The calibration report (docs/report.md): PNG images rendered offscreen with
// VTK (no Qt, no window; an own Xvfb when no X display is reachable) and a
// report.json that summarises the result and lists the images.
//
//   scene.png              robot base frame, object placements, camera frusta
//   residuals_per_image.png  RMS residual of every image (bar chart)
//   residual_vectors.png   residual vectors at their observed image positions
//   residual_field.png     mean residual vector per image cell
//   report.json
//
// An image whose data is missing (e.g. no residuals) is skipped and the
// reason recorded in report.json "notes".
#pragma once

#include <string>

#include "report_input.h"
#include "robocal/status.h"

namespace robocal::report {

Status RenderReport(const ReportInput& input, const std::string& out_dir);

}  // namespace robocal::report
