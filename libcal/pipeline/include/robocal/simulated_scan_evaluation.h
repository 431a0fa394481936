// The evaluation of a simulated 3D cell (paper Section 7.2; docs/evaluation.md
// "3D sensors"): the metrics of scan_evaluation.h (E_RMS eq. 42, E_T, E_R at
// the reference pose, distance d) with scans that the TRUE sensor takes by
// ray casting the target (scan_simulator.h) and the surface matching
// (scan_matching.h) finds the object in, starting from the pose the model
// under test predicts:
//   step 5 (scan at q1): T_s_w predicted by the model, T_s_t,M T_b_t1^-1 T_b_w,M;
//   step 8 (scan at q2): T_s2_w, the reference pose the model aimed at.
// Used by `robocal evaluate` for simulated cells and `robocal bench paper-3d`.
#pragma once

#include <string>
#include <vector>

#include "robocal/rigid3.h"
#include "robocal/scan_evaluation.h"
#include "robocal/scan_matching.h"
#include "robocal/scan_simulator.h"
#include "robocal/sensor_model.h"
#include "robocal/status.h"
#include "robocal/system_state.h"
#include "robocal/target_model.h"

namespace robocal {

struct SimulatedScanEvaluationOptions {
  ScanEvaluationOptions evaluation;  // poses, d, seed, station; centre_w is set here
  // The evaluation scans: the default projector-camera geometry (1944 x
  // 1200 rays, scan_simulator.h) with the sensor's working range, every
  // pixel_stride-th ray, no table, no outliers; noise from the sensor's
  // PointCovariance when add_noise (off by default: the metrics then
  // measure the models, not the evaluation scans' noise).
  int pixel_stride = 4;
  bool add_noise = false;
  SurfaceMatcherOptions matching;
};

struct SimulatedScanEvaluation {
  std::vector<Rigid3d> flange_poses;  // T_b_t1, the same for every model
  std::vector<ScanModelEvaluation> models;
};

// Draws the evaluation poses once for `truth` and scores every model
// (name, state) on them. Errors: no pose can be drawn, or every pose of a
// model fails.
StatusOr<SimulatedScanEvaluation> EvaluateSimulatedScanCell(
    const SystemState& truth, const std::vector<std::pair<std::string, SystemState>>& models,
    const PointSensor& sensor, const SurfaceTarget& target,
    const SimulatedScanEvaluationOptions& options);

}  // namespace robocal
