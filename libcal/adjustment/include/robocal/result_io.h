// result.json, the output of `robocal calibrate` (docs/adjustment.md
// "result.json"). Values SI; keys with other units carry them (dx_px).
//
//   {"format": "robocal-result", "version": 1, "dataset": "/abs/cell.json",
//    "converged": true, "iterations": 7, "sigma0": 0.98, "redundancy": 41759,
//    "num_observations": 41800, "num_unknowns": 41, "rms_px": 0.97,
//    "linear_solver": "DENSE_NORMAL_CHOLESKY", "solver_message": "...",
//    "F_threshold": {"alpha_0.01": 6.64, "alpha_0.001": 10.83},
//    "timings": {"jacobian_s": .., "solve_s": .., "covariance_s": .., "total_s": ..},
//    "parameters": [{"name": "joint2.a", "value": 1.2e-4, "std": 3e-6, "unit": "m",
//                    "estimated": true, "T": 1600.0, "p_value": 0.0,
//                    "significant": true, "highly_significant": true}, ...],
//    "estimated_names": [...], "covariance": [[...]], "correlation": [[...]],
//    "residuals": [{"capture": 0, "station": 0, "point_id": 12, "dx_px": .., "dy_px": ..}],
//    "notes": [...],
//    "state": {"robot": {"name": "ur5e", "joints": [{"type": "revolute", "theta": 0,
//              "d": 0.1625, "a": 0, "alpha": 1.5708, "beta": 0}, ...]},
//              "offsets": [...], "hand_eye": [6], "world_base": [[6], ...],
//              "sensor_plugin": "camera", "distortion": "division",
//              "intrinsic_names": [...], "intrinsic_units": [...], "intrinsics": [...]}}
//
// Scans (Gauss-Helmert, scan_calibration.h) add, with "functional_model":
// "gauss_helmert" (cameras: "gauss_markov"), "sigma0_unit": "m",
//    "rms_distance_m": .., "correspondence_changes": [312, 4, 0],
//    "scan_residuals": [{"scan": 0, "station": 0, "point": 17, "face": 5,
//                        "distance_m": 4.1e-4, "correction_m": [x, y, z]}, ...]
// (d of eq. 28 signed, v of eqs. 38-39); "residuals" is then empty.
//
// T and p_value are null when not defined (parameter not estimated; T
// infinite for noise-free data).
#pragma once

#include <string>

#include "robocal/calibration.h"
#include "robocal/status.h"
#include "robocal/system_state.h"

namespace robocal {

constexpr const char* kResultFormatName = "robocal-result";
constexpr int kResultFormatVersion = 1;

// The text of result.json; `dataset_path` may be empty.
std::string CalibrationResultJson(const CalibrationResult& result, const std::string& dataset_path);

// Writes result.json atomically (temporary file, then rename).
Status WriteCalibrationResult(const CalibrationResult& result, const std::string& dataset_path,
                              const std::string& path);

// Reads a result.json back (everything CalibrationResultJson writes).
StatusOr<CalibrationResult> ReadCalibrationResult(const std::string& path);

// Only the estimated system ("state"), for `robocal evaluate`.
StatusOr<SystemState> ReadResultState(const std::string& path);

}  // namespace robocal
