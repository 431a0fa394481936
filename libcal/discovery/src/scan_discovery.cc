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

#include "robocal/parameter_blocks.h"
#include "robocal/parameter_name.h"

namespace robocal {
namespace {

// Candidate name -> the interior parameter of the point sensor it frees.
const std::vector<std::pair<std::string, std::string>>& SensorCandidates() {
  static const std::vector<std::pair<std::string, std::string>> list = {
      {"sensor.depth_scale", "depth_scale"}, {"sensor.depth_offset", "depth_offset"}};
  return list;
}

std::string Format(const char* format, double a, double b = 0.0, double c = 0.0) {
  char text[256];
  std::snprintf(text, sizeof(text), format, a, b, c);
  return text;
}

// The score test of every candidate outside the model at the solution of
// `linearization`, Holm over the identifiable ones.
std::vector<CandidateResult> ScoreScanCandidates(const ScanLinearization& linearization,
                                                 SystemState state,
                                                 const std::vector<std::string>& estimated,
                                                 double* sigma0_m) {
  const ScoreTester tester(linearization.linearization, linearization.names,
                           linearization.redundancy);
  *sigma0_m = std::sqrt(tester.Sigma0Squared());
  const auto ranges = ParameterRangesOf(&state);
  const std::set<std::string> in_model(estimated.begin(), estimated.end());
  std::vector<CandidateResult> results;
  for (const Candidate& candidate : ScanCandidates(state, estimated)) {
    bool inside = false;
    for (const std::string& name : candidate.parameters) inside |= in_model.count(name) != 0;
    if (inside) continue;
    CandidateResult result;
    result.candidate = candidate;
    result.test = tester.Test(candidate.parameters);
    for (size_t k = 0; k < candidate.parameters.size() && result.test.identifiable(); ++k) {
      const auto range = ranges.find(candidate.parameters[k]);
      if (range == ranges.end()) continue;
      const double value = GetNamedValue(candidate.parameters[k], state).value() +
                           result.test.estimates(static_cast<int>(k));
      result.in_range &= value >= range->second.first && value <= range->second.second;
    }
    results.push_back(std::move(result));
  }
  AssignHolmAdjusted(&results);
  return results;
}

const ParameterEstimate* FindEstimate(const CalibrationResult& result, const std::string& name) {
  for (const ParameterEstimate& p : result.parameters) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

}  // namespace

bool ScanDiscoveryOptions::IsValid(std::string* error) const {
  return DiscoveryLoopOptions::IsValid(error) && calibration.IsValid(error);
}

std::vector<Candidate> ScanCandidates(const SystemState& state,
                                      const std::vector<std::string>& estimated) {
  std::vector<Candidate> candidates;
  for (const auto& [name, component] : SensorCandidates()) {
    const auto found =
        std::find(state.intrinsic_names.begin(), state.intrinsic_names.end(), component);
    if (found == state.intrinsic_names.end()) continue;
    candidates.push_back({name, "", {"camera." + component}, "depth", false,
                          component == "depth_scale"
                              ? "p_s = m (1 + s) + o m / |m|: scale of the measured depth, 1"
                              : "p_s = m (1 + s) + o m / |m|: offset along the ray, m"});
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

StatusOr<double> ScanPredictionRms(const ScanCalibrationInput& like,
                                   const std::vector<ScanObservations>& scans,
                                   const SystemState& state) {
  if (like.sensor == nullptr) return Status::Error("scan prediction: no point sensor");
  const double* intrinsics = state.intrinsics.empty() ? nullptr : state.intrinsics.data();
  double sum = 0.0;
  long count = 0;
  for (const ScanObservations& scan : scans) {
    if (scan.station < 0 || scan.station >= static_cast<int>(state.world_base.size())) {
      return Status::Error("scan prediction: " + scan.label + ": no station " +
                           std::to_string(scan.station));
    }
    const Rigid3d T_b_t = scan.T_b_t ? *scan.T_b_t : state.T_b_t(*scan.joints);
    const Rigid3d T_w_s = SensorFromWorld(state.T_s_t(), T_b_t, state.T_b_w(scan.station)).Inverse();
    for (size_t k = 0; k < scan.points_s.size(); ++k) {
      if (!scan.selected.empty() && !scan.selected[k]) continue;
      Eigen::Vector3d p_s;
      like.sensor->CorrectPoint(intrinsics, scan.points_s[k], &p_s, nullptr, nullptr);
      const Eigen::Vector3d p_w = T_w_s * p_s;
      int face = scan.faces.empty() ? (like.assign_face ? like.assign_face(p_w) : -1)
                                    : scan.faces[k];
      if (face < 0 || face >= static_cast<int>(like.faces.size())) continue;
      const SurfaceFace& plane = like.faces[static_cast<size_t>(face)];
      const double d = plane.normal_w.dot(p_w) - plane.offset_m;
      sum += d * d;
      ++count;
    }
  }
  if (count == 0) return Status::Error("scan prediction: no held-out point lies on a used face");
  return std::sqrt(sum / static_cast<double>(count));
}

StatusOr<ScanDiscoveryReport> DiscoverScanModelGaps(const ScanCalibrationInput& fit,
                                                    const std::vector<ScanObservations>& holdout,
                                                    const ScanDiscoveryOptions& options,
                                                    const DiscoveryProgress& progress) {
  std::string error;
  if (!options.IsValid(&error)) return Status::Error("scan discovery options: " + error);
  const auto say = [&](const std::string& line) {
    if (progress) progress(line);
  };
  ScanDiscoveryReport report;
  ScanCalibrationInput model = fit;
  ScanLinearization linearization;
  StatusOr<CalibrationResult> current = CalibrateScans(model, options.calibration, &linearization);
  if (!current.ok()) return Status::Error("baseline fit: " + current.message());
  model.start = current->state;
  model.estimated = current->estimated_names;
  double holdout_rms = 0.0;
  if (!holdout.empty()) {
    StatusOr<double> rms = ScanPredictionRms(model, holdout, current->state);
    if (!rms.ok()) return rms.status();
    holdout_rms = *rms;
  }
  report.rms_holdout_baseline_m = holdout_rms;
  say(Format("baseline: sigma0 %.4g mm, held-out RMS %.4g mm", current->sigma0 * 1e3,
             holdout_rms * 1e3));
  report.stop_reason = "max_iterations reached";
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    ScanDiscoveryIteration it;
    it.index = iteration;
    it.rms_holdout_m = holdout_rms;
    it.candidates = ScoreScanCandidates(linearization, model.start, model.estimated, &it.sigma0_m);
    if (iteration == 0) {
      for (const CandidateResult& c : it.candidates) {
        if (!c.test.identifiable()) report.unidentifiable.push_back(c.candidate.name);
      }
    }
    const CandidateResult* winner = nullptr;
    for (const CandidateResult& c : it.candidates) {
      if (!c.test.identifiable() || c.p_holm >= options.alpha) continue;
      if (c.test.separability < options.min_separability || !c.in_range) continue;
      if (winner == nullptr || c.test.p_value < winner->test.p_value) winner = &c;
    }
    if (winner == nullptr) {
      it.decision = "no candidate is significant after Holm, separable and in range";
      report.stop_reason = "no candidate significant";
      report.iterations.push_back(std::move(it));
      break;
    }
    ScanCalibrationInput extended = model;
    for (const std::string& name : winner->candidate.parameters) extended.estimated.push_back(name);
    ScanLinearization extended_linearization;
    StatusOr<CalibrationResult> refit =
        CalibrateScans(extended, options.calibration, &extended_linearization);
    if (!refit.ok()) return Status::Error("refit with " + winner->candidate.name + ": " + refit.message());
    double after = 0.0;
    if (!holdout.empty()) {
      StatusOr<double> rms = ScanPredictionRms(extended, holdout, refit->state);
      if (!rms.ok()) return rms.status();
      after = *rms;
    }
    it.winner = winner->candidate.name;
    it.rms_holdout_after_m = after;
    it.sigma0_after_m = refit->sigma0;
    for (const std::string& name : winner->candidate.parameters) {
      const ParameterEstimate* estimate = FindEstimate(*refit, name);
      if (estimate == nullptr) continue;
      it.added.push_back({name, estimate->value, estimate->std, estimate->T, estimate->significant});
    }
    if (!holdout.empty() && !(after < holdout_rms)) {
      it.decision = it.winner + " refused: held-out RMS " + Format("%.4g -> %.4g mm", holdout_rms * 1e3, after * 1e3);
      it.winner.clear();
      report.stop_reason = "held-out RMS stopped improving";
      report.iterations.push_back(std::move(it));
      break;
    }
    it.decision = it.winner + " added: held-out RMS " +
                  Format("%.4g -> %.4g mm", holdout_rms * 1e3, after * 1e3);
    say("iteration " + std::to_string(iteration) + ": " + it.decision);
    report.named.push_back(it.winner);
    model = extended;
    model.start = refit->state;
    model.estimated = refit->estimated_names;
    current = std::move(refit);
    linearization = std::move(extended_linearization);
    holdout_rms = after;
    report.iterations.push_back(std::move(it));
  }
  report.rms_holdout_final_m = holdout_rms;
  report.final_result = std::move(current).value();
  report.final_estimated = model.estimated;
  return report;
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
  StatusOr<ScanDiscoveryReport> report = DiscoverScanModelGaps(fit, holdout_scans, options, progress);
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
  const ScanDiscoveryReport& report = discovery.report;
  ojson iterations = ojson::array();
  for (const ScanDiscoveryIteration& step : report.iterations) {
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
                          {"sigma0_mm", Number(step.sigma0_m * 1e3)},
                          {"rms_holdout_mm", Number(step.rms_holdout_m * 1e3)},
                          {"winner", step.winner},
                          {"decision", step.decision},
                          {"added", added},
                          {"sigma0_after_mm", Number(step.sigma0_after_m * 1e3)},
                          {"rms_holdout_after_mm", Number(step.rms_holdout_after_m * 1e3)},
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
        {"max_iterations", options.max_iterations}}},
      {"named", report.named},
      {"stop_reason", report.stop_reason},
      {"rms_holdout_baseline_mm", Number(report.rms_holdout_baseline_m * 1e3)},
      {"rms_holdout_final_mm", Number(report.rms_holdout_final_m * 1e3)},
      {"sigma0_final_mm", Number(report.final_result.sigma0 * 1e3)},
      {"unidentifiable", report.unidentifiable},
      {"iterations", iterations}};
  return root.dump(2) + "\n";
}

}  // namespace robocal
