// Discovery on image observations (discovery.h): the Gauss-Markov model of
// the reprojection errors as DiscoveryObservations of the one loop
// (discovery_loop.h), with the candidate-effect library (effect_library.h).
#include "robocal/discovery.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <set>

#include "robocal/adjustment_problem.h"
#include "robocal/discovery_loop.h"
#include "robocal/local_structure.h"
#include "robocal/parameter_blocks.h"

namespace robocal {
namespace {

// The reprojection model of the fit captures, the held-out captures, and the
// library's candidates (effect_library.h) at every hook.
class ImageDiscoveryObservations final : public DiscoveryObservations {
 public:
  ImageDiscoveryObservations(const CalibrationProblemInput& fit,
                             const std::vector<CaptureObservations>& holdout,
                             const Eigen::Vector2d& image_centre_px,
                             const CalibrationOptions& calibration, int num_threads)
      : fit_(fit), holdout_(holdout), image_centre_px_(image_centre_px),
        calibration_(calibration), num_threads_(num_threads) {}

  StatusOr<CalibrationResult> Fit(const ModelUnderTest& model) const override {
    return Calibrate(With(model), calibration_);
  }

  const SensorModel* Sensor() const override { return fit_.sensor; }

  // Every library candidate outside the model, tested at once: the state with
  // the whole library enabled at 0 (EnableEffectLibrary) linearised at x^.
  StatusOr<CandidateScores> Score(const ModelUnderTest& model) const override {
    SystemState all = model.state;
    Status enabled = EnableEffectLibrary(image_centre_px_, &all, fit_.HandEyeOnly());
    if (!enabled.ok()) return enabled;
    CalibrationProblemInput input = With(model);
    input.start = all;
    AdjustmentProblem problem(&all);
    Status status = problem.SetEstimated(model.estimated);
    if (!status.ok()) return status;
    std::vector<std::string> notes;
    status = AddReprojectionTerms(input, &problem, &notes);
    if (!status.ok()) return status;
    status = problem.Finalize();
    if (!status.ok()) return status;
    const Linearization lin = problem.Linearize(num_threads_, true);
    CandidateScores scores;
    scores.redundancy = problem.Redundancy();
    scores.tester = std::make_unique<ScoreTester>(lin, problem.ParameterNames(), scores.redundancy);
    scores.sigma0 = std::sqrt(scores.tester->Sigma0Squared());
    ScoreCandidatesOutside(LibraryCandidates(all, model.estimated, fit_.HandEyeOnly()), model.estimated,
                           &all, &scores);
    return scores;
  }

  StatusOr<Eigen::VectorXd> HoldoutResiduals(const ModelUnderTest& model) const override {
    return PredictionResiduals(With(model), holdout_, model.state);
  }

  std::vector<int> FitGroupStations() const override {
    std::vector<int> stations;
    for (const CaptureObservations& capture : fit_.captures) stations.push_back(capture.station);
    return stations;
  }

  StatusOr<CalibrationResult> FitLeavingOut(const ModelUnderTest& model,
                                            const std::vector<bool>& left_out) const override {
    CalibrationProblemInput input = With(model);
    input.captures.clear();
    for (size_t j = 0; j < fit_.captures.size(); ++j) {
      if (j >= left_out.size() || !left_out[j]) input.captures.push_back(fit_.captures[j]);
    }
    return Calibrate(input, calibration_);
  }

  StatusOr<std::unique_ptr<AdjustmentProblem>> FitProblem(const ModelUnderTest& model,
                                                          SystemState* state) const override {
    CalibrationProblemInput input = With(model);
    auto problem = std::make_unique<AdjustmentProblem>(state);
    ROBOCAL_RETURN_IF_ERROR(problem->SetEstimated(input.estimated));
    std::vector<std::string> notes;
    ROBOCAL_RETURN_IF_ERROR(AddReprojectionTerms(input, problem.get(), &notes));
    ROBOCAL_RETURN_IF_ERROR(problem->Finalize());
    return problem;
  }
  int NumThreads() const override { return num_threads_; }

  StatusOr<std::vector<Eigen::VectorXd>> PredictFitGroups(
      const ModelUnderTest& model, const std::vector<bool>& selected) const override {
    std::vector<Eigen::VectorXd> predicted(fit_.captures.size());
    const CalibrationProblemInput like = With(model);
    for (size_t j = 0; j < fit_.captures.size(); ++j) {
      if (j >= selected.size() || !selected[j]) continue;
      StatusOr<Eigen::VectorXd> residuals = PredictionResiduals(like, {fit_.captures[j]}, model.state);
      if (residuals.ok()) predicted[j] = std::move(residuals).value();
    }
    return predicted;
  }

  Status Extend(const Candidate& candidate, ModelUnderTest* model) const override {
    if (ParameterBlockRegistry::Global().Find(candidate.kind) != nullptr &&
        !model->state.extensions.count(candidate.kind)) {
      SystemState all = model->state;
      Status enable = EnableEffectLibrary(image_centre_px_, &all, fit_.HandEyeOnly());
      if (!enable.ok()) return enable;
      model->state.extensions[candidate.kind] = all.extensions.at(candidate.kind);
    }
    EstimateInCanonicalOrder(candidate.parameters, model);
    return Status::Ok();
  }

  std::string SeparatedBy(const Candidate& a, const Candidate& b) const override {
    const bool joint_a = a.variable.rfind("joint", 0) == 0, joint_b = b.variable.rfind("joint", 0) == 0;
    if (joint_a && joint_b) {
      return "poses that move the joints over wider, independent ranges, or a payload change "
             "(separates elasticity from angle-periodic errors)";
    }
    if (!joint_a && !joint_b) return "other plate tilts and points over the whole image";
    return "random pose order, other plate tilts and points over the whole image";
  }

  double FitRms(const CalibrationResult& result) const override { return result.rms_px; }
  int RowsPerPoint() const override { return 2; }
  std::string Unit() const override { return "px"; }
  bool HandEyeOnly() const override { return fit_.HandEyeOnly(); }

  // Cells of the image with significant local structure (local_structure.h),
  // the three strongest named with where they are.
  std::vector<UnexplainedStructure> LocalStructure(const ModelUnderTest& model,
                                                   const CalibrationResult& result,
                                                   double alpha) const override {
    if (fit_.sensor == nullptr) return {};
    const std::vector<LocalCell> cells =
        LocalImageStructure(With(model), result, fit_.sensor->ImageWidth(), fit_.sensor->ImageHeight());
    std::string where;
    int significant = 0;
    for (const LocalCell& cell : cells) {
      if (cell.p_holm >= alpha) continue;
      if (++significant > 3) continue;
      char text[200];
      std::snprintf(text, sizeof(text), "%su %.0f-%.0f px, v %.0f-%.0f px (T = %.1f, p_holm = %.2g, field RMS %.2f px)",
                    where.empty() ? "" : "; ", cell.u_min, cell.u_max, cell.v_min, cell.v_max, cell.T,
                    cell.p_holm, cell.rms_px);
      where += text;
    }
    if (significant == 0) return {};
    return {{"unexplained.image_position", 0, cells.front().T, cells.front().p_holm,
             "local structure that no named effect explains, in " + std::to_string(significant) +
                 " of " + std::to_string(cells.size()) + " image cells: " + where}};
  }

  std::vector<ResidualDiagnostic> Diagnostics(const ModelUnderTest& model,
                                              const CalibrationResult& result) const override {
    return ResidualDiagnostics(With(model), result, image_centre_px_);
  }

 private:
  CalibrationProblemInput With(const ModelUnderTest& model) const {
    CalibrationProblemInput input = fit_;
    input.start = model.state;
    input.estimated = model.estimated;
    return input;
  }

  const CalibrationProblemInput& fit_;
  const std::vector<CaptureObservations>& holdout_;
  Eigen::Vector2d image_centre_px_;
  CalibrationOptions calibration_;
  int num_threads_ = 1;
};

}  // namespace

bool DiscoveryOptions::IsValid(std::string* error) const {
  return DiscoveryLoopOptions::IsValid(error) && calibration.IsValid(error);
}

StatusOr<Eigen::VectorXd> PredictionResiduals(const CalibrationProblemInput& like,
                                              const std::vector<CaptureObservations>& captures,
                                              const SystemState& state) {
  if (captures.empty()) return Eigen::VectorXd();
  SystemState copy = state;
  CalibrationProblemInput input = like;
  input.start = copy;
  input.captures = captures;
  input.estimated.clear();
  AdjustmentProblem problem(&copy);
  std::vector<std::string> notes;
  Status status = AddReprojectionTerms(input, &problem, &notes);
  if (!status.ok()) return status;
  status = problem.Finalize();
  if (!status.ok()) return status;
  const Linearization lin = problem.Linearize(1, false);
  if (problem.NumObservationRows() == 0) return Status::Error("no held-out point projects into the camera");
  Eigen::VectorXd residuals(problem.NumObservationRows());
  int row = 0;
  for (const Eigen::VectorXd& term : lin.residuals) {
    residuals.segment(row, term.size()) = term;
    row += static_cast<int>(term.size());
  }
  return residuals;
}

// RMS = sqrt(|e|^2 / n_points), e the whitened residuals of PredictionResiduals.
StatusOr<double> PredictionRms(const CalibrationProblemInput& like,
                               const std::vector<CaptureObservations>& captures,
                               const SystemState& state) {
  StatusOr<Eigen::VectorXd> residuals = PredictionResiduals(like, captures, state);
  if (!residuals.ok()) return residuals.status();
  if (residuals->size() == 0) return 0.0;
  return std::sqrt(residuals->squaredNorm() / (0.5 * static_cast<double>(residuals->size())));
}
StatusOr<std::vector<CandidateResult>> ScoreCandidates(const CalibrationProblemInput& fit,
                                                       const SystemState& state,
                                                       const Eigen::Vector2d& image_centre_px,
                                                       int num_threads, double* sigma0,
                                                       std::vector<EquivalenceClass>* classes) {
  const ImageDiscoveryObservations observations(fit, {}, image_centre_px, CalibrationOptions(),
                                                num_threads);
  StatusOr<CandidateScores> scores = observations.Score({state, fit.estimated});
  if (!scores.ok()) return scores.status();
  std::vector<EquivalenceClass> found = ClassifyCandidates(observations, &*scores);
  if (sigma0 != nullptr) *sigma0 = scores->sigma0;
  if (classes != nullptr) *classes = std::move(found);
  return std::move(scores->candidates);
}

StatusOr<DiscoveryReport> DiscoverModelGaps(const CalibrationProblemInput& fit,
                                            const std::vector<CaptureObservations>& holdout,
                                            const Eigen::Vector2d& image_centre_px,
                                            const DiscoveryOptions& options,
                                            const DiscoveryProgress& progress) {
  std::string error;
  if (!options.IsValid(&error)) return Status::Error("discovery options: " + error);
  Status registered = RegisterEffectLibrary();
  if (!registered.ok()) return registered;
  const ImageDiscoveryObservations observations(fit, holdout, image_centre_px, options.calibration,
                                                options.num_threads);
  return RunDiscoveryLoop(observations, {fit.start, fit.estimated}, options, progress);
}

}  // namespace robocal
