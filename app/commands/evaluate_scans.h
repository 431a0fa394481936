// `robocal evaluate DATASET --result --truth -o` for a simulated 3D cell
// (a dataset of point clouds, e.g. from `robocal simulate --scenario
// paper-3d`): E_RMS (eq. 42), E_T, E_R of the nominal and the calibrated
// model (docs/evaluation.md "3D sensors"); app/commands/evaluate_scans.cc.
#pragma once

#include <cstdint>
#include <string>

#include "robocal/dataset.h"

namespace robocal::cli {

struct ScanEvaluateRequest {
  std::string result;
  std::string truth;
  std::string nominal_result;  // empty: hand-eye and world-base fitted with nominal kinematics
  std::string out;
  int poses = 0;            // 0: truth.json's
  double distance_m = 0.0;  // 0: truth.json's
  std::uint64_t seed = 1;
  bool noisy_scans = false; // the sensor's noise on the evaluation scans
};

// Throws CommandError (exit 2 bad input, 1 failure); writes request.out atomically.
void RunEvaluateSimulatedScans(const Dataset& dataset, const ScanEvaluateRequest& request);

}  // namespace robocal::cli
