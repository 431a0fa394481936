#include "metrology_discovery.h"

#include <cmath>
#include <memory>
#include <set>

#include "metrology_calibration.h"
#include "robocal/effect_library.h"
#include "robocal/parameter_blocks.h"
#include "robocal/scan_discovery.h"
#include "robocal/score_test.h"

namespace robocal::metrology {
namespace {

Eigen::VectorXd Concatenate(const std::vector<Eigen::VectorXd>& parts) {
  Eigen::Index size = 0;
  for (const Eigen::VectorXd& part : parts) size += part.size();
  Eigen::VectorXd out(size);
  Eigen::Index at = 0;
  for (const Eigen::VectorXd& part : parts) {
    out.segment(at, part.size()) = part;
    at += part.size();
  }
  return out;
}

class MetrologyDiscoveryObservations final : public DiscoveryObservations {
 public:
  MetrologyDiscoveryObservations(const MetrologyDataset& fit, const MetrologyDataset& holdout,
                                 const DiscoveryOptions& options)
      : fit_(fit), holdout_(holdout), options_(options) {}

  StatusOr<CalibrationResult> Fit(const ModelUnderTest& model) const override {
    return FitCaptures(model, fit_.captures);
  }

  // The linearisation at the solution `model` with the columns of every
  // parameter outside it, the library's robot effects enabled at 0.
  StatusOr<CandidateScores> Score(const ModelUnderTest& model) const override {
    ModelUnderTest scoring = model;
    ROBOCAL_RETURN_IF_ERROR(EnableRobotEffectLibrary(&scoring.state));
    MetrologyProblemInput input = Input(scoring, fit_.captures);
    SystemState state = input.start;
    AdjustmentProblem problem(&state);
    ROBOCAL_RETURN_IF_ERROR(problem.SetEstimated(input.estimated));
    ROBOCAL_RETURN_IF_ERROR(AddMetrologyTerms(input, &problem));
    ROBOCAL_RETURN_IF_ERROR(problem.Finalize());
    const Linearization linearization = problem.Linearize(options_.num_threads, true);
    CandidateScores scores;
    scores.redundancy = problem.Redundancy();
    scores.tester = std::make_unique<ScoreTester>(linearization, problem.ParameterNames(),
                                                  problem.Redundancy());
    scores.sigma0 = std::sqrt(scores.tester->Sigma0Squared());
    std::vector<Candidate> candidates = ScanCandidates(state, model.estimated, nullptr);
    for (Candidate& candidate : LibraryCandidates(state, model.estimated, false)) {
      const ParameterBlockKind* kind = ParameterBlockRegistry::Global().Find(candidate.kind);
      if (kind == nullptr || !ActsOnTheRobot(*kind)) continue;
      if (candidate.variable == "time" && !EveryCaptureHasTime()) continue;
      candidates.push_back(std::move(candidate));
    }
    ScoreCandidatesOutside(candidates, model.estimated, &state, &scores);
    return scores;
  }

  StatusOr<Eigen::VectorXd> HoldoutResiduals(const ModelUnderTest& model) const override {
    if (holdout_.captures.empty()) return Eigen::VectorXd();
    StatusOr<std::vector<Eigen::VectorXd>> rows =
        WhitenedResiduals(model.state, fit_.sensor, holdout_.captures);
    if (!rows.ok()) return rows.status();
    return Concatenate(*rows);
  }

  Status Extend(const Candidate& candidate, ModelUnderTest* model) const override {
    if (!candidate.kind.empty() && !model->state.extensions.count(candidate.kind)) {
      ROBOCAL_RETURN_IF_ERROR(EnableExtensionBlock(candidate.kind, &model->state));
    }
    EstimateInCanonicalOrder(candidate.parameters, model);
    return Status::Ok();
  }

  std::string SeparatedBy(const Candidate& /*a*/, const Candidate& /*b*/) const override {
    return "poses that move the joints over wider, independent ranges (and loads)";
  }

  // The RMS over observations of the whitened residual's norm, as the loop's
  // held-out RMS: sqrt(v^T P v * rows per observation / rows).
  double FitRms(const CalibrationResult& result) const override {
    if (result.num_observations <= 0) return 0.0;
    return result.sigma0 * std::sqrt(static_cast<double>(result.redundancy) * RowsPerPoint() /
                                     result.num_observations);
  }
  int RowsPerPoint() const override { return fit_.sensor.kind == MetrologyKind::kTrackerPoints ? 3 : 6; }
  // Whitened with the stated sigma: residuals in units of it.
  std::string Unit() const override { return "sigma"; }
  bool HandEyeOnly() const override { return false; }

  std::vector<int> FitGroupStations() const override {
    std::vector<int> stations;
    for (const MetrologyCapture& capture : fit_.captures) stations.push_back(capture.station);
    return stations;
  }

  StatusOr<CalibrationResult> FitLeavingOut(const ModelUnderTest& model,
                                            const std::vector<bool>& left_out) const override {
    std::vector<MetrologyCapture> captures;
    for (size_t j = 0; j < fit_.captures.size(); ++j) {
      if (j >= left_out.size() || !left_out[j]) captures.push_back(fit_.captures[j]);
    }
    return FitCaptures(model, captures);
  }

  StatusOr<std::vector<Eigen::VectorXd>> PredictFitGroups(
      const ModelUnderTest& model, const std::vector<bool>& selected) const override {
    std::vector<Eigen::VectorXd> predicted(fit_.captures.size());
    for (size_t j = 0; j < fit_.captures.size(); ++j) {
      if (j >= selected.size() || !selected[j]) continue;
      StatusOr<std::vector<Eigen::VectorXd>> rows =
          WhitenedResiduals(model.state, fit_.sensor, {fit_.captures[j]});
      if (rows.ok()) predicted[j] = rows->front();
    }
    return predicted;
  }

 private:
  bool EveryCaptureHasTime() const {
    for (const MetrologyCapture& capture : fit_.captures) {
      if (!capture.time_s) return false;
    }
    return true;
  }

  MetrologyProblemInput Input(const ModelUnderTest& model, const std::vector<MetrologyCapture>& captures) const {
    MetrologyProblemInput input;
    input.start = model.state;
    input.estimated = model.estimated;
    input.captures = captures;
    input.sensor = fit_.sensor;
    return input;
  }

  StatusOr<CalibrationResult> FitCaptures(const ModelUnderTest& model,
                                          const std::vector<MetrologyCapture>& captures) const {
    StatusOr<MetrologyCalibration> calibration =
        CalibrateMetrology(Input(model, captures), options_.calibration);
    if (!calibration.ok()) return calibration.status();
    return std::move(calibration->result);
  }

  const MetrologyDataset& fit_;
  const MetrologyDataset& holdout_;
  DiscoveryOptions options_;
};

}  // namespace

StatusOr<MetrologyDiscovery> DiscoverOnMetrologyDataset(const MetrologyDataset& dataset,
                                                        const HoldoutOptions& holdout,
                                                        const DiscoveryOptions& options,
                                                        const DiscoveryProgress& progress) {
  std::string error;
  if (!holdout.IsValid(&error) || !options.IsValid(&error)) return Status::Error(error);
  ROBOCAL_RETURN_IF_ERROR(RegisterEffectLibrary());
  std::vector<int> station_of;
  for (const MetrologyCapture& capture : dataset.captures) station_of.push_back(capture.station);
  const std::vector<bool> held_out = HoldoutSplit(station_of, holdout.fraction, holdout.seed);
  MetrologyDataset fit = dataset, holdout_set = dataset;
  fit.captures.clear();
  holdout_set.captures.clear();
  MetrologyDiscovery out;
  for (size_t j = 0; j < dataset.captures.size(); ++j) {
    (held_out[j] ? holdout_set : fit).captures.push_back(dataset.captures[j]);
    (held_out[j] ? out.holdout_captures : out.fit_captures).push_back(dataset.captures[j].label);
  }
  if (progress) {
    progress("split: " + std::to_string(fit.captures.size()) + " fit captures, " +
             std::to_string(holdout_set.captures.size()) + " held out (seed " +
             std::to_string(holdout.seed) + ")");
  }
  StatusOr<SystemState> start = MetrologyStartState(fit);
  if (!start.ok()) return start.status();
  StatusOr<std::vector<std::string>> estimated = MetrologyEstimatedNames(fit, *start, {}, {});
  if (!estimated.ok()) return estimated.status();
  const MetrologyDiscoveryObservations observations(fit, holdout_set, options);
  StatusOr<DiscoveryReport> report =
      RunDiscoveryLoop(observations, {*start, *estimated}, options, progress);
  if (!report.ok()) return report.status();
  out.report = std::move(report).value();
  return out;
}

}  // namespace robocal::metrology
