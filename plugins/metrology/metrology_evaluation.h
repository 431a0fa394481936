// Evaluation of a calibrated metrology model on held-out captures (issue 22
// item 4; the metrology analogue of paper Section 7.1):
//   E_RMS = sqrt(1/n sum_k |p(x^) - p^_k|^2)    over the held-out reflector
//           positions (tracker_points) or body positions (tracker_6dof), m
//   E_R   = 1/n sum_j angle(R^_j^T R_j(x^))     over the held-out body poses
//           (tracker_6dof; 0 for tracker_points), rad
// beside the same numbers of the nominal model: the calibration on the same
// fit captures with the joint offsets fixed at 0 (poses and reflector offsets
// still estimated), so that the difference is the kinematic calibration's.
// The held-out captures come from a second file (robocal simulate
// writes holdout.json) or every k-th capture of the dataset (SplitHoldout).
#pragma once

#include <string>
#include <vector>

#include "metrology_calibration.h"
#include "metrology_dataset.h"
#include "robocal/status.h"

namespace robocal::metrology {

struct MetrologyModelScore {
  std::string model;        // "nominal", "calibrated"
  double E_RMS_m = 0.0;
  double E_R_rad = 0.0;
  double max_position_m = 0.0;  // largest held-out position error
  int observations = 0;
};

struct MetrologyEvaluation {
  MetrologyModelScore nominal, calibrated;
  int fit_captures = 0, holdout_captures = 0;
};

// Every `every`-th capture (j % every == every - 1) into `holdout`, the rest
// into `fit` (both keep the dataset's sensor, stations and start values).
void SplitHoldout(const MetrologyDataset& dataset, int every, MetrologyDataset* fit,
                  MetrologyDataset* holdout);

// The nominal model of `fit`: its calibration with every joint offset fixed.
StatusOr<MetrologyCalibration> CalibrateNominalMetrology(const MetrologyDataset& fit,
                                                         const AdjustmentOptions& options);

StatusOr<MetrologyModelScore> ScoreMetrologyModel(const std::string& model, const SystemState& state,
                                                  const MetrologyDataset& holdout);

// Nominal and `calibrated` (a state of the fit data, e.g. from result.json)
// on `holdout`. Errors: held-out captures at a station the model has no pose for.
StatusOr<MetrologyEvaluation> EvaluateMetrology(const MetrologyDataset& fit,
                                                const MetrologyDataset& holdout,
                                                const SystemState& calibrated,
                                                const AdjustmentOptions& options);

// evaluation.json: {"format": "robocal-metrology-evaluation", "models": {...}, "reduction": ...}
std::string MetrologyEvaluationJson(const MetrologyEvaluation& evaluation);

}  // namespace robocal::metrology
