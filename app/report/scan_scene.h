// What the report shows of a 3D sensor (a dataset of point clouds, docs/
// report.md "3D sensors"): the CAD object of the dataset's surface target,
// one scan in the cell and the signed point-to-plane residuals of every scan
// under the calibrated model. No VTK here.
//
// A measured point m of capture j (in s) goes to the object frame by the
// calibrated chain (paper eqs. 5, 6, 28):
//   p_s = g(m, i)                               the sensor's correction
//   p_b = T_b_s,j * p_s,   T_b_s,j = T_b_t(q_j, Delta) * T_s_t^-1
//   p_w = T_b_w,l^-1 * p_b                      l the station of capture j
// and its residual is the signed distance to the plane of its nearest face,
// d = n_w . p_w - offset (eq. 28), when that face is one the conditions use
// and lies within max_distance_m (the correspondence gate of the scan
// pipeline), and when its foot on that plane lies on the face; points
// nearest to an unused face or beside the object are no residuals.
// result.json's own scan_residuals hold d at x^ for the preprocessed points
// but not the points, so the report recomputes d for the measured ones.
#pragma once

#include <string>

#include "report_input.h"
#include "robocal/dataset.h"

namespace robocal::report {

// Subsampling of the clouds (deterministic strides).
constexpr int kMaxResidualPointsPerScan = 3000;
constexpr int kMaxDrawnScanPoints = 20000;

// Fills input->scans from the dataset's target and clouds with the poses of
// input->captures and input->stations; what cannot be read becomes a note.
void AddScanScene(const Dataset& dataset, ReportInput* input);

}  // namespace robocal::report
