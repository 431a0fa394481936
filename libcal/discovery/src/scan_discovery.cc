// Model-gap discovery on 3D scans (scan_discovery.h; docs/discovery.md
// "Scan datasets").
#include "robocal/scan_discovery.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include <nlohmann/json.hpp>

#include "json_numbers.h"

#include "robocal/discovery_loop.h"
#include "robocal/parameter_blocks.h"
#include "robocal/parameter_name.h"

namespace robocal {
namespace {

// The Gauss-Helmert model of the fit scans, its candidates those of the
// sensor, the fixed kinematic parameters and the library's robot effects.
class ScanDiscoveryObservations final : public DiscoveryObservations {
 public:
  ScanDiscoveryObservations(const ScanCalibrationInput& fit, const std::vector<ScanObservations>& holdout,
                            const ScanCalibrationOptions& calibration)
      : fit_(fit), holdout_(holdout), calibration_(calibration) {}

  StatusOr<CalibrationResult> Fit(const ModelUnderTest& model) const override {
    return CalibrateScans(With(model), calibration_, nullptr);
  }

  const SensorModel* Sensor() const override { return fit_.sensor; }

  // The linearisation at the solution `model` with the columns of every
  // parameter outside it: the model with the library's robot effects
  // enabled at 0 (not estimated) adjusted from its solution, which it keeps
  // (the effects are 0), by CalibrateScans with its linearisation.
  StatusOr<CandidateScores> Score(const ModelUnderTest& model) const override {
    ModelUnderTest scoring = model;
    if (!fit_.HandEyeOnly()) {
      Status enabled = EnableRobotEffectLibrary(&scoring.state);
      if (!enabled.ok()) return enabled;
    }
    ScanLinearization linearization;
    StatusOr<CalibrationResult> at_solution = CalibrateScans(With(scoring), calibration_, &linearization);
    if (!at_solution.ok()) return at_solution.status();
    CandidateScores scores;
    scores.redundancy = linearization.redundancy;
    scores.tester = std::make_unique<ScoreTester>(linearization.linearization, linearization.names,
                                                  linearization.redundancy);
    scores.sigma0 = std::sqrt(scores.tester->Sigma0Squared());
    SystemState& state = scoring.state;
    std::vector<Candidate> candidates = ScanCandidates(state, model.estimated, fit_.sensor);
    if (!fit_.HandEyeOnly()) {
      // Not the capture-time effects: scans carry no time, and the capture
      // index a scan would get changes with every subset of a fold.
      for (Candidate& candidate : LibraryCandidates(state, model.estimated, false)) {
        const ParameterBlockKind* kind = ParameterBlockRegistry::Global().Find(candidate.kind);
        if (kind != nullptr && ActsOnTheRobot(*kind) && candidate.variable != "time") {
          candidates.push_back(std::move(candidate));
        }
      }
    }
    ScoreCandidatesOutside(candidates, model.estimated, &state, &scores);
    return scores;
  }

  StatusOr<Eigen::VectorXd> HoldoutResiduals(const ModelUnderTest& model) const override {
    if (holdout_.empty()) return Eigen::VectorXd();
    return ScanPredictionResiduals(fit_, holdout_, model.state, calibration_.sensor_covariance);
  }

  std::vector<int> FitGroupStations() const override {
    std::vector<int> stations;
    for (const ScanObservations& scan : fit_.scans) stations.push_back(scan.station);
    return stations;
  }

  StatusOr<CalibrationResult> FitLeavingOut(const ModelUnderTest& model,
                                            const std::vector<bool>& left_out) const override {
    ScanCalibrationInput input = With(model);
    input.scans.clear();
    for (size_t j = 0; j < fit_.scans.size(); ++j) {
      if (j >= left_out.size() || !left_out[j]) input.scans.push_back(fit_.scans[j]);
    }
    return CalibrateScans(input, calibration_, nullptr);
  }

  // The stochastic model of the whole fit set (ReferenceVariance over fit_),
  // so that every group is whitened alike.
  StatusOr<std::vector<Eigen::VectorXd>> PredictFitGroups(
      const ModelUnderTest& model, const std::vector<bool>& selected) const override {
    std::vector<Eigen::VectorXd> predicted(fit_.scans.size());
    for (size_t j = 0; j < fit_.scans.size(); ++j) {
      if (j >= selected.size() || !selected[j]) continue;
      StatusOr<Eigen::VectorXd> residuals = ScanPredictionResiduals(
          fit_, {fit_.scans[j]}, model.state, calibration_.sensor_covariance);
      if (residuals.ok()) predicted[j] = std::move(residuals).value();
    }
    return predicted;
  }

  Status Extend(const Candidate& candidate, ModelUnderTest* model) const override {
    if (!candidate.kind.empty() && !model->state.extensions.count(candidate.kind)) {
      Status enabled = EnableExtensionBlock(candidate.kind, &model->state);
      if (!enabled.ok()) return enabled;
    }
    EstimateInCanonicalOrder(candidate.parameters, model);
    return Status::Ok();
  }

  std::string SeparatedBy(const Candidate& a, const Candidate& b) const override {
    if (a.variable == "depth" || b.variable == "depth") {
      return "scans over a wider range of depths and of angles of incidence";
    }
    return "poses that move the joints over wider, independent ranges";
  }

  double FitRms(const CalibrationResult& result) const override { return result.rms_distance_m; }
  int RowsPerPoint() const override { return 1; }
  std::string Unit() const override { return "m"; }
  std::string DisplayUnit() const override { return "mm"; }
  double DisplayScale() const override { return 1e3; }
  bool HandEyeOnly() const override { return fit_.HandEyeOnly(); }

 private:
  ScanCalibrationInput With(const ModelUnderTest& model) const {
    ScanCalibrationInput input = fit_;
    input.start = model.state;
    input.estimated = model.estimated;
    return input;
  }

  const ScanCalibrationInput& fit_;
  const std::vector<ScanObservations>& holdout_;
  ScanCalibrationOptions calibration_;
};

}  // namespace

bool ScanDiscoveryOptions::IsValid(std::string* error) const {
  return DiscoveryLoopOptions::IsValid(error) && calibration.IsValid(error);
}

std::vector<Candidate> ScanCandidates(const SystemState& state,
                                      const std::vector<std::string>& estimated,
                                      const SensorModel* sensor) {
  std::vector<Candidate> candidates;
  // The sensor's interior parameters whose 0 means no effect (e.g. a depth
  // scale and offset): the sensor says which, discovery lists none itself.
  if (sensor != nullptr) {
    for (const ParameterInfo& parameter : sensor->Parameters()) {
      if (!SensorZeroMeansNoEffect(*sensor, state, parameter.name)) continue;
      candidates.push_back({"sensor." + parameter.name, "", {"camera." + parameter.name}, "depth",
                            false,
                            "interior parameter " + parameter.name + " [" + parameter.unit +
                                "] of the " + sensor->Name() + " sensor, 0 = no effect"});
    }
  }
  // Built-in kinematic parameters that are not estimated (fixed by default or by the job).
  const std::set<std::string> free(estimated.begin(), estimated.end());
  for (const NamedValue& value : FlattenState(state)) {
    ParameterName parsed;
    if (!ParseParameterName(value.name, &parsed) || parsed.kind != "joint") continue;
    if (free.count(value.name) != 0) continue;
    candidates.push_back({value.name, "", {value.name}, "kinematics", false,
                          "built-in parameter fixed in the current model"});
  }
  return candidates;
}

StatusOr<Eigen::VectorXd> ScanPredictionResiduals(const ScanCalibrationInput& like,
                                                  const std::vector<ScanObservations>& scans,
                                                  const SystemState& state, bool sensor_covariance) {
  if (like.sensor == nullptr) return Status::Error("scan prediction: no point sensor");
  const double* intrinsics = state.intrinsics.empty() ? nullptr : state.intrinsics.data();
  const double reference_variance = ReferenceVariance(like, sensor_covariance);
  std::vector<double> residuals;
  const StatusOr<std::vector<Rigid3d>> poses = ScanSensorPoses(like, scans, state);
  if (!poses.ok()) return poses.status();
  for (size_t j = 0; j < scans.size(); ++j) {
    const ScanObservations& scan = scans[j];
    const Rigid3d T_w_s = (*poses)[j].Inverse();
    for (size_t k = 0; k < scan.points_s.size(); ++k) {
      if (!scan.selected.empty() && !scan.selected[k]) continue;
      Eigen::Vector3d p_s;
      Eigen::Matrix3d d_point_d_measured;
      like.sensor->CorrectPoint(intrinsics, scan.points_s[k], &p_s, &d_point_d_measured, nullptr);
      const Eigen::Vector3d p_w = T_w_s * p_s;
      int face = scan.faces.empty() ? (like.assign_face ? like.assign_face(p_w) : -1)
                                    : scan.faces[k];
      if (face < 0 || face >= static_cast<int>(like.faces.size())) continue;
      const SurfaceFace& plane = like.faces[static_cast<size_t>(face)];
      const double d = plane.normal_w.dot(p_w) - plane.offset_m;
      const Eigen::Matrix3d cofactor =
          sensor_covariance ? Eigen::Matrix3d(like.sensor->PointCovariance(scan.points_s[k]) / reference_variance)
                            : Eigen::Matrix3d::Identity();
      const Eigen::RowVector3d b =
          plane.normal_w.transpose() * T_w_s.rotation * d_point_d_measured;
      const double variance = b * cofactor * b.transpose();
      if (!(variance > 0.0)) continue;
      residuals.push_back(d / std::sqrt(variance));
    }
  }
  if (residuals.empty()) return Status::Error("scan prediction: no held-out point lies on a used face");
  return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(residuals.data(),
                                                           static_cast<Eigen::Index>(residuals.size())));
}

StatusOr<DiscoveryReport> DiscoverScanModelGaps(const ScanCalibrationInput& fit,
                                                const std::vector<ScanObservations>& holdout,
                                                const ScanDiscoveryOptions& options,
                                                const DiscoveryProgress& progress) {
  std::string error;
  if (!options.IsValid(&error)) return Status::Error("scan discovery options: " + error);
  const ScanDiscoveryObservations observations(fit, holdout, options.calibration);
  return RunDiscoveryLoop(observations, {fit.start, fit.estimated}, options, progress);
}

StatusOr<ScanDatasetDiscovery> DiscoverOnScanDataset(const Dataset& dataset,
                                                     const HoldoutOptions& holdout,
                                                     const ScanDiscoveryOptions& options,
                                                     const ScanCalibrationJob& job_in,
                                                     const DiscoveryProgress& progress,
                                                     PipelineStage* stage) {
  PipelineStage ignored;
  if (stage == nullptr) stage = &ignored;
  *stage = PipelineStage::kInput;
  std::string error;
  if (!holdout.IsValid(&error) || !options.IsValid(&error)) return Status::Error(error);
  ScanCalibrationJob job = job_in;
  job.options = options.calibration;
  StatusOr<ScanCalibrationRun> run = RunScanCalibration(dataset, job, stage);
  if (!run.ok()) return Status::Error("scan pipeline: " + run.message());
  ScanDatasetDiscovery out;
  out.run = std::move(run).value();
  const ScanCalibrationInput& all = out.run.input;
  std::vector<int> station_of;
  for (const ScanObservations& scan : all.scans) station_of.push_back(scan.station);
  const std::vector<bool> held_out = HoldoutSplit(station_of, holdout.fraction, holdout.seed);
  ScanCalibrationInput fit = all;
  fit.scans.clear();
  std::vector<ScanObservations> holdout_scans;
  for (size_t j = 0; j < all.scans.size(); ++j) {
    (held_out[j] ? holdout_scans : fit.scans).push_back(all.scans[j]);
    (held_out[j] ? out.holdout_scans : out.fit_scans).push_back(all.scans[j].label);
  }
  if (progress) {
    progress("split: " + std::to_string(fit.scans.size()) + " fit scans, " +
             std::to_string(holdout_scans.size()) + " held out (seed " +
             std::to_string(holdout.seed) + ")");
  }
  *stage = PipelineStage::kAdjustment;
  StatusOr<DiscoveryReport> report = DiscoverScanModelGaps(fit, holdout_scans, options, progress);
  if (!report.ok()) return report.status();
  out.report = std::move(report).value();
  *stage = PipelineStage::kDone;
  return out;
}

namespace {

using discovery_json::Number;
using discovery_json::ojson;
using discovery_json::Vector;

}  // namespace

std::string ScanDiscoveryJson(const ScanDatasetDiscovery& discovery, const std::string& dataset,
                              const HoldoutOptions& holdout, const ScanDiscoveryOptions& options) {
  const DiscoveryReport& report = discovery.report;
  ojson iterations = ojson::array();
  for (const DiscoveryIteration& step : report.iterations) {
    ojson candidates = ojson::array();
    for (const CandidateResult& c : step.candidates) {
      candidates.push_back(discovery_json::CandidateJson(c));
    }
    ojson added = ojson::array();
    for (const AddedParameter& a : step.added) {
      added.push_back({{"name", a.name},
                       {"value", Number(a.value)},
                       {"std", Number(a.std)},
                       {"T", Number(a.T)},
                       {"significant", a.significant}});
    }
    iterations.push_back({{"index", step.index},
                          {"sigma0_mm", Number(step.sigma0 * 1e3)},
                          {"rms_holdout_mm", Number(step.rms_holdout * 1e3)},
                          {"winner", step.winner},
                          {"decision", step.decision},
                          {"added", added},
                          {"holdout_z", Number(step.holdout_z)},
                          {"holdout_p", Number(step.holdout_p)},
                          {"sigma0_after_mm", Number(step.sigma0_after * 1e3)},
                          {"rms_holdout_after_mm", Number(step.rms_holdout_after * 1e3)},
                          {"cross_validation", discovery_json::CrossValidationJson(step, 1e3)},
                          {"dropped", step.dropped},
                          {"candidates", candidates}});
  }
  const ojson root = {
      {"format", "robocal discovery"},
      {"version", 1},
      {"functional_model", "gauss_helmert"},
      {"dataset", dataset},
      {"split",
       {{"holdout_fraction", holdout.fraction},
        {"seed", holdout.seed},
        {"fit_captures", discovery.fit_scans},
        {"holdout_captures", discovery.holdout_scans}}},
      {"options",
       {{"alpha", options.alpha},
        {"min_separability", options.min_separability},
        {"max_iterations", options.max_iterations},
        {"decision_folds", report.decision_folds}}},
      {"named", report.named},
      {"dropped", discovery_json::DroppedJson(report)},
      {"stop_reason", report.stop_reason},
      {"rms_holdout_baseline_mm", Number(report.rms_holdout_baseline * 1e3)},
      {"rms_holdout_final_mm", Number(report.rms_holdout_final * 1e3)},
      {"sigma0_final_mm", Number(report.final_result.sigma0 * 1e3)},
      {"unidentifiable", report.unidentifiable},
      {"notes", report.notes},
      {"iterations", iterations}};
  return root.dump(2) + "\n";
}

}  // namespace robocal
