// Model-gap discovery on a camera dataset (docs/discovery.md): detection,
// the held-out split before any fit, the baseline through the camera
// pipeline (camera_calibration.h) on the fit captures, then the loop of
// discovery.h. `robocal discover` and `robocal bench discover` use it.
#pragma once

#include <string>
#include <vector>

#include "robocal/camera_calibration.h"
#include "robocal/dataset.h"
#include "robocal/discovery.h"
#include "robocal/discovery_io.h"
#include "robocal/holdout_split.h"
#include "robocal/status.h"

namespace robocal {

struct DatasetDiscovery {
  DiscoveryReport report;
  DiscoveryRunInfo info;
  CalibrationProblemInput fit;                 // baseline solution as start
  std::vector<CaptureObservations> holdout;
  Eigen::Vector2d image_centre_px = Eigen::Vector2d::Zero();
  std::unique_ptr<ProjectiveSensor> sensor;    // fit.sensor points here
};

// Errors: *stage says where (kInput / kDetection: bad input).
StatusOr<DatasetDiscovery> DiscoverOnDataset(Dataset* dataset, const HoldoutOptions& holdout,
                                             const DiscoveryOptions& options,
                                             const CameraCalibrationJob& job,
                                             const DiscoveryProgress& progress,
                                             PipelineStage* stage);

// k-fold cross-validated RMS (px) of the model `estimated` from `start` over
// `captures` (folds by AssignFolds): each fold predicted from a fit to the others.
StatusOr<double> CrossValidatedRms(const CalibrationProblemInput& input, int folds,
                                   std::uint64_t seed, const CalibrationOptions& options);

// Noncentrality lambda = p^T S p / sigma^2 of extension values `values` (by
// full name) under the design of `input` at input.start (what the score test
// would see with noise sigma_px), for controlled-difficulty benches.
StatusOr<double> Noncentrality(const CalibrationProblemInput& input,
                               const Eigen::Vector2d& image_centre_px,
                               const std::map<std::string, double>& values, double sigma_px);

}  // namespace robocal
