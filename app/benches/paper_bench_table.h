// The table and CSV of the paper benches (`robocal bench paper-camera`,
// `robocal bench paper-3d`; docs/evaluation.md "Benchmark"): one row per
// level of an experiment (noise, error factor, poses; fixed parameters at
// truth or nominal), the means over the repeats of the parameter errors
// against the truth, the reported sigmas, sigma0 and E_RMS / E_T / E_R of the
// nominal and the calibrated model. Only the units of the noise, sigma0 and
// E_RMS differ between the two (px for cameras, mm for 3D sensors).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "robocal/calibration.h"
#include "robocal/simulator.h"
#include "robocal/system_state.h"

namespace robocal::cli {

// One setting of the simulation (a point on an experiment's x axis).
struct BenchLevel {
  int experiment = 0;
  FixedAt fixed_at = FixedAt::kTruth;
  double noise = 1.0;  // in BenchUnits::noise (px or mm)
  double error_factor = 1.0;
  int poses = 15;
};

// Means over the repeats of one level.
struct BenchLevelResult {
  BenchLevel level;
  int runs = 0;
  int failed = 0;
  // Mean |Delta^ - Delta| over the estimated offsets (comparable with the
  // sigmas) and over the fixed ones (non-zero only with fixed_at = nominal).
  double joint_length_error = 0, joint_angle_error = 0;
  double fixed_length_error = 0, fixed_angle_error = 0;
  double hand_eye_translation_error = 0, hand_eye_rotation_error = 0;
  double joint_length_sigma = 0, joint_angle_sigma = 0;  // mean reported sigma (estimated ones)
  double hand_eye_translation_sigma = 0, hand_eye_rotation_sigma = 0;  // |(s_x, s_y, s_z)|
  double sigma0 = 0;                                     // in BenchUnits::observation
  double nominal_E_RMS = 0, nominal_E_T = 0, nominal_E_R = 0;  // E_RMS in BenchUnits::observation
  double calibrated_E_RMS = 0, calibrated_E_T = 0, calibrated_E_R = 0;
  double matching_seconds_per_scan = 0;  // 3D only
  double seconds = 0;
};

struct BenchUnits {
  std::string observation = "px";  // unit of the noise, sigma0 and E_RMS: "px" or "mm"
  bool matching_time = false;      // print and write matching_s_per_scan
};

// Adds one repeat's parameter errors and sigmas (result against truth) and
// sigma0 (times sigma0_scale, into the observation unit) to *sums.
void AddParameterErrors(const CalibrationResult& result, const SystemState& truth,
                        double sigma0_scale, BenchLevelResult* sums);

// One repeat: false with *message when a step failed.
using BenchRepeat = std::function<bool(const BenchLevel& level, std::uint64_t seed,
                                       BenchLevelResult* sums, std::string* message)>;

struct BenchRunOptions {
  std::string label = "bench";  // of the progress bar, e.g. "bench paper-camera"
  bool quiet = false;           // no progress bar, progress lines or table rows
  std::vector<BenchLevelResult>* results = nullptr;  // when set: every level's means
};

// Runs `repeats` repeats (seeds 1..repeats) of every level, prints the table
// header once (`title` above it) and a row per level (through one Progress
// over all runs: a bar on a terminal, plain lines otherwise), and returns
// the CSV text (header and rows).
std::string RunBenchLevels(const std::string& title, const std::vector<BenchLevel>& levels,
                           int repeats, const BenchUnits& units, const BenchRepeat& repeat,
                           const BenchRunOptions& options = {});

}  // namespace robocal::cli
