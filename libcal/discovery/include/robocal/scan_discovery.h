// Model-gap discovery on 3D scans (docs/discovery.md "Scan datasets"): the
// Gauss-Helmert model of the point-to-plane conditions (scan_calibration.h)
// as DiscoveryObservations of the one loop (discovery_loop.h), with the
// score tests taken from the linearisation at the solution of each fit, and
// the held-out distances of scans the fit did not see.
//
// Candidates (ScanCandidates):
//   sensor.<name>        each interior parameter camera.<name> of the point
//                        sensor whose 0 means no effect, as the sensor's own
//                        StartValues say (plugins/structured_light:
//                        depth_scale and depth_offset, both fixed by default;
//                        a sensor without such parameters has none)
//   <built-in name>      every kinematic parameter the model keeps fixed
//                        (joint1.theta, joint6.d, ...), as for cameras
//   <library robot effect> joint<i>.elastic, .elastic_gravity, .cyclic<k>, .scale and
//                        unexplained.joint<i>_angle through the chain hooks (not the
//                        capture-time effects: scans carry no time)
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
#include "robocal/sensor_model.h"
#include "robocal/status.h"

namespace robocal {

// The loop's options and the fits'. Scan datasets hold few scans, each
// weakly determining the depth terms: no fixing proposals, and 10 folds for
// the decisions (5 folds of 3 scans left the decisive fits too uncertain).
struct ScanDiscoveryOptions : DiscoveryLoopOptions {
  ScanDiscoveryOptions() {
    max_iterations = 4;
    propose_fixing = false;
    decision_folds = 10;
  }
  ScanCalibrationOptions calibration;  // the baseline and the refits

  bool IsValid(std::string* error) const;
};

// The candidates for `state` (ScanCandidates above): "sensor.<name>" for each
// interior parameter of `sensor` (may be null: none) whose 0 means no effect
// (SensorZeroMeansNoEffect), and the built-in kinematic parameters that are
// not estimated.
std::vector<Candidate> ScanCandidates(const SystemState& state,
                                      const std::vector<std::string>& estimated,
                                      const SensorModel* sensor);

// The whitened point-to-plane distances r_k = sqrt(w_k) d_k, d_k = n_w .
// (T_w_s g(m_k, i)) - o_w, w_k = 1 / (b_k Q_ll,k b_k^T), b_k = n_w^T R_w_s
// dg/dm, of the points of `scans` at `state` (m), with the stochastic model
// of CalibrateScans (Q_ll,k = C_k / sigma_ref^2 with sigma_ref^2 over the
// scans of `like`, or I without sensor_covariance); faces as given by a
// scan, else by `assign_face` (points without a face are left out).
// Error: no point has a face.
StatusOr<Eigen::VectorXd> ScanPredictionResiduals(const ScanCalibrationInput& like,
                                                  const std::vector<ScanObservations>& scans,
                                                  const SystemState& state, bool sensor_covariance);

// `fit.start` is the start of the baseline (e.g. the pipeline's initialised
// state) and fit.estimated its estimated set; `holdout` are scans the fit
// does not see (same stations, sensor and faces).
StatusOr<DiscoveryReport> DiscoverScanModelGaps(const ScanCalibrationInput& fit,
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
  DiscoveryReport report;  // RMS values and sigma0 in m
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
