// Model-gap discovery on 3D scans (docs/discovery.md "Scan datasets"): the
// score test of the parameters a Gauss-Helmert model keeps fixed, at the
// baseline solution, through the one adjustment core (CalibrateScans with
// its linearisation at x^, scan_calibration.h), and the loop of discovery.h
// with the held-out RMS distance of scans the fit did not see.
//
// Candidates (ScanCandidates):
//   sensor.depth_scale   camera.depth_scale of the point sensor, p_s = m (1 + s) + ...
//   sensor.depth_offset  camera.depth_offset, p_s = ... + o m / |m|
//                        (plugins/structured_light: both fixed by default; a
//                        sensor without them has no sensor candidates)
//   <built-in name>      every kinematic parameter the model keeps fixed
//                        (joint1.theta, joint6.d, ...), as for cameras
// The Gauss-Helmert conditions have no model-extension hooks, so the
// library's effects (joint<i>.elastic, drift, ...) are not candidates here
// (docs/discovery.md "Not in the library yet").
//
// Per iteration, with the whitened conditions r_k = sqrt(w_k) f_k(x, l^_k)
// of scan_calibration.h as v: T, p, Holm over the family, predicted values,
// separability (score_test.h). The winner is the candidate with the smallest
// p among those with p_holm < alpha, separability >= min_separability and
// predicted values in the physical range; it is freed, the model refitted,
// Gruen's test run on it, and kept when the held-out RMS distance falls.
// The loop stops when no candidate is significant, when the held-out RMS
// does not fall, or after max_iterations.
#pragma once

#include <string>
#include <vector>

#include "robocal/dataset.h"
#include "robocal/discovery.h"
#include "robocal/effect_library.h"
#include "robocal/holdout_split.h"
#include "robocal/scan_calibration.h"
#include "robocal/scan_pipeline.h"
#include "robocal/score_test.h"
#include "robocal/status.h"

namespace robocal {

struct ScanDiscoveryOptions : DiscoveryLoopOptions {
  ScanDiscoveryOptions() { max_iterations = 4; }
  ScanCalibrationOptions calibration;  // the baseline and the refits

  bool IsValid(std::string* error) const;
};

struct ScanDiscoveryIteration {
  int index = 0;
  double sigma0_m = 0.0;          // of the model scored in this iteration
  double rms_holdout_m = 0.0;
  std::vector<CandidateResult> candidates;
  std::string winner;             // candidate added ("" if none)
  std::vector<AddedParameter> added;
  double rms_holdout_after_m = 0.0, sigma0_after_m = 0.0;
  std::string decision;           // one line
};

struct ScanDiscoveryReport {
  std::vector<ScanDiscoveryIteration> iterations;
  std::vector<std::string> named;             // candidates added, in order
  std::vector<std::string> unidentifiable;    // candidates the data cannot identify
  std::string stop_reason;
  double rms_holdout_baseline_m = 0.0, rms_holdout_final_m = 0.0;
  CalibrationResult final_result;
  std::vector<std::string> final_estimated;
};

// The candidates for `state` (ScanCandidates above); the sensor's interior
// parameter names are read from state.intrinsic_names.
std::vector<Candidate> ScanCandidates(const SystemState& state,
                                      const std::vector<std::string>& estimated);

// RMS of the point-to-plane distances d = n_w . (T_w_s g(m, i)) - o_w of the
// points of `scans` at `state` (m); faces as given by a scan, else by
// `assign_face` (points without a face are left out). Error: no point has a face.
StatusOr<double> ScanPredictionRms(const ScanCalibrationInput& like,
                                   const std::vector<ScanObservations>& scans,
                                   const SystemState& state);

// `fit.start` is the start of the baseline (e.g. the pipeline's initialised
// state) and fit.estimated its estimated set; `holdout` are scans the fit
// does not see (same stations, sensor and faces).
StatusOr<ScanDiscoveryReport> DiscoverScanModelGaps(const ScanCalibrationInput& fit,
                                                    const std::vector<ScanObservations>& holdout,
                                                    const ScanDiscoveryOptions& options,
                                                    const DiscoveryProgress& progress = {});

// On a scan dataset (every capture a point cloud): the scan pipeline
// (scan_pipeline.h: reading, matching, preprocessing, initialisation) over
// every capture, then the held-out split of its matched scans (HoldoutSplit,
// stratified by station, made before the discovery fits), and the baseline
// and the loop on the fit scans only, from the pipeline's initialised start.
// (The pipeline also adjusts all scans once; that result is not used.)
struct ScanDatasetDiscovery {
  ScanDiscoveryReport report;
  std::vector<std::string> fit_scans, holdout_scans;  // capture labels
  ScanCalibrationRun run;  // sensor, target and the adjusted input
};
// Errors: *stage (may be null) says where (kInput: bad input).
StatusOr<ScanDatasetDiscovery> DiscoverOnScanDataset(const Dataset& dataset,
                                                     const HoldoutOptions& holdout,
                                                     const ScanDiscoveryOptions& options,
                                                     const ScanCalibrationJob& job,
                                                     const DiscoveryProgress& progress,
                                                     PipelineStage* stage);

// discovery.json of a scan dataset (docs/discovery.md "Scan datasets").
std::string ScanDiscoveryJson(const ScanDatasetDiscovery& discovery, const std::string& dataset,
                              const HoldoutOptions& holdout, const ScanDiscoveryOptions& options);

}  // namespace robocal
