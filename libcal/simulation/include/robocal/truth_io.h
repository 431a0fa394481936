// truth.json, the ground truth a simulation was made from, and reading the
// "parameters" list shared by truth.json and result.json (docs/simulation.md
// "truth.json"):
//
//   {"format": "robocal-truth", "version": 1, "scenario": "paper_camera",
//    "seed": 1, "dataset_fingerprints": ["fnv1a64:..."], "noise_px": 1.0, "error_factor": 1.0, "fixed_at": "truth",
//    "fixed_parameters": ["joint1.theta", ...],
//    "folded_into_dataset_robot": ["joint1.theta", ...],
//    "evaluation": {"distance_m": 0.5, "poses": 10},
//    "parameters": [{"name": "joint2.a", "value": 1.2e-4, "unit": "m"}, ...],
//    "captures": [{"station": 0, "joints_deg": [...], "tilt_deg": 31.2, "visible_fraction": 0.83}]}
//
// Offsets are relative to the dataset's robot model (which, with
// fixed_at = truth, already carries the true values of the fixed parameters).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "robocal/simulator.h"
#include "robocal/status.h"
#include "robocal/system_state.h"

namespace robocal {

struct TruthInfo {
  std::vector<NamedValue> parameters;
  std::uint64_t seed = 0;
  double noise_px = 0.0;
  double error_factor = 0.0;
  std::string fixed_at;
  std::vector<std::string> fixed_parameters;
  double evaluation_distance = 0.5;  // m
  int evaluation_poses = 10;
};

// The text of truth.json; with the fingerprints (robocal/fingerprint.h) of
// the dataset files written from the simulation, "dataset_fingerprints".
std::string TruthJson(const Simulation& simulation, const Scenario& scenario,
                      const std::vector<std::string>& dataset_fingerprints = {});

// Writes truth.json atomically.
Status SaveTruth(const Simulation& simulation, const Scenario& scenario, const std::string& path,
                 const std::vector<std::string>& dataset_fingerprints = {});

StatusOr<TruthInfo> LoadTruth(const std::string& path);

// The "parameters" array of truth.json or result.json: [{name, value, ...}].
StatusOr<std::vector<NamedValue>> LoadParameterValues(const std::string& path);

// Sets every value in `state`; an unknown name is an error naming `file`.
Status ApplyNamedValues(const std::vector<NamedValue>& values, const std::string& file,
                        SystemState* state);

}  // namespace robocal
