#include "metrology_evaluation.h"

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

#include "robocal/parameter_blocks.h"

namespace robocal::metrology {

void SplitHoldout(const MetrologyDataset& dataset, int every, MetrologyDataset* fit,
                  MetrologyDataset* holdout) {
  ROBOCAL_CHECK(every >= 2, "hold out every " << every << "-th capture");
  *fit = dataset;
  *holdout = dataset;
  fit->captures.clear();
  holdout->captures.clear();
  for (size_t j = 0; j < dataset.captures.size(); ++j) {
    (static_cast<int>(j) % every == every - 1 ? holdout : fit)->captures.push_back(dataset.captures[j]);
  }
}

StatusOr<MetrologyCalibration> CalibrateNominalMetrology(const MetrologyDataset& fit,
                                                         const AdjustmentOptions& options) {
  StatusOr<MetrologyProblemInput> input = MetrologyProblemOf(fit, {}, {});
  if (!input.ok()) return input.status();
  std::vector<std::string> poses_only;
  for (const std::string& name : input->estimated) {
    if (name.rfind("joint", 0) != 0) poses_only.push_back(name);
  }
  input->estimated = std::move(poses_only);
  return CalibrateMetrology(*input, options);
}

StatusOr<MetrologyModelScore> ScoreMetrologyModel(const std::string& model, const SystemState& state,
                                                  const MetrologyDataset& holdout) {
  StatusOr<std::vector<MetrologyResidual>> residuals =
      PredictResiduals(state, holdout.sensor, holdout.captures);
  if (!residuals.ok()) return residuals.status().WithPrefix(holdout.path + ": ");
  MetrologyModelScore score;
  score.model = model;
  double rotation_unused = 0.0;
  RmsOf(*residuals, &score.E_RMS_m, &rotation_unused);
  double angle_sum = 0.0;
  for (const MetrologyResidual& r : *residuals) {
    score.max_position_m = std::max(score.max_position_m, r.error.head<3>().norm());
    if (r.error.size() == 6) angle_sum += r.error.tail<3>().norm();
  }
  score.observations = static_cast<int>(residuals->size());
  score.E_R_rad = residuals->empty() ? 0.0 : angle_sum / static_cast<double>(residuals->size());
  return score;
}

StatusOr<MetrologyEvaluation> EvaluateMetrology(const MetrologyDataset& fit,
                                                const MetrologyDataset& holdout,
                                                const SystemState& calibrated,
                                                const AdjustmentOptions& options) {
  if (holdout.captures.empty()) return Status::Error(holdout.path + ": no held-out captures");
  StatusOr<MetrologyCalibration> nominal = CalibrateNominalMetrology(fit, options);
  if (!nominal.ok()) return nominal.status().WithPrefix("nominal model: ");
  MetrologyEvaluation evaluation;
  evaluation.fit_captures = static_cast<int>(fit.captures.size());
  evaluation.holdout_captures = static_cast<int>(holdout.captures.size());
  StatusOr<MetrologyModelScore> nominal_score =
      ScoreMetrologyModel("nominal", nominal->result.state, holdout);
  if (!nominal_score.ok()) return nominal_score.status();
  StatusOr<MetrologyModelScore> calibrated_score = ScoreMetrologyModel("calibrated", calibrated, holdout);
  if (!calibrated_score.ok()) return calibrated_score.status();
  evaluation.nominal = *nominal_score;
  evaluation.calibrated = *calibrated_score;
  return evaluation;
}

std::string MetrologyEvaluationJson(const MetrologyEvaluation& evaluation) {
  const auto model = [](const MetrologyModelScore& score) {
    return nlohmann::json{{"E_RMS_mm", score.E_RMS_m * 1e3},
                          {"E_R_deg", score.E_R_rad * 180.0 / M_PI},
                          {"max_position_error_mm", score.max_position_m * 1e3},
                          {"observations", score.observations}};
  };
  nlohmann::json document = {
      {"format", "robocal-metrology-evaluation"},
      {"version", 1},
      {"fit_captures", evaluation.fit_captures},
      {"holdout_captures", evaluation.holdout_captures},
      {"models", {{"nominal", model(evaluation.nominal)}, {"calibrated", model(evaluation.calibrated)}}}};
  if (evaluation.nominal.E_RMS_m > 0.0) {
    document["reduction"] = {{"E_RMS", evaluation.calibrated.E_RMS_m / evaluation.nominal.E_RMS_m}};
    if (evaluation.nominal.E_R_rad > 0.0) {
      document["reduction"]["E_R"] = evaluation.calibrated.E_R_rad / evaluation.nominal.E_R_rad;
    }
  }
  return document.dump(2) + "\n";
}

}  // namespace robocal::metrology
