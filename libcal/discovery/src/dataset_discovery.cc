#include "robocal/dataset_discovery.h"

#include <cmath>
#include <set>

#include "robocal/adjustment_problem.h"
#include "robocal/circle_bias.h"
#include "robocal/effect_library.h"
#include "robocal/image_observations.h"
#include "robocal/nominal_model.h"
#include "robocal/plugin_context.h"

namespace robocal {
namespace {

Eigen::Vector2d ImageCentre(const SystemState& state) {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  for (size_t k = 0; k < state.intrinsic_names.size(); ++k) {
    if (state.intrinsic_names[k] == "cx") centre.x() = state.intrinsics[k];
    if (state.intrinsic_names[k] == "cy") centre.y() = state.intrinsics[k];
  }
  return centre;
}

std::string Label(size_t station, size_t capture) {
  return "stations[" + std::to_string(station) + "].captures[" + std::to_string(capture) + "]";
}

// The baseline solution as start, its estimated set, without the points and
// captures the gross-error test rejected.
CalibrationProblemInput FitInput(const CameraCalibrationRun& run) {
  CalibrationProblemInput fit = run.input;
  fit.start = run.result.state;
  fit.estimated = run.result.estimated_names;
  std::set<std::pair<int, int>> rejected;
  for (const RejectedPoint& point : run.result.rejected_points) rejected.insert({point.capture, point.point_id});
  std::set<int> rejected_captures;
  for (const RejectedCapture& capture : run.result.rejected_captures) rejected_captures.insert(capture.capture);
  std::vector<CaptureObservations> kept;
  for (size_t j = 0; j < fit.captures.size(); ++j) {
    if (rejected_captures.count(static_cast<int>(j))) continue;
    CaptureObservations capture = fit.captures[j];
    std::vector<ImagePoint> points;
    std::vector<double> weights;
    for (size_t k = 0; k < capture.points.size(); ++k) {
      if (rejected.count({static_cast<int>(j), capture.points[k].id})) continue;
      points.push_back(capture.points[k]);
      if (!capture.weights.empty()) weights.push_back(capture.weights[k]);
    }
    capture.points = std::move(points);
    capture.weights = std::move(weights);
    if (!capture.points.empty()) kept.push_back(std::move(capture));
  }
  fit.captures = std::move(kept);
  return fit;
}

// The perspective bias of circle centres (paper Section 5.6, circle_bias.h)
// removed from detected ellipse centres at the baseline solution x^:
//   l_corrected = l_raw - b(x^),  b = centre(ellipse of the projected circle) - pi(T_s_w p_w)
// The baseline's bias-correction rounds do this inside RunCameraCalibration
// but return the raw points; the discovery fits, the score tests and the
// held-out captures need the same corrected points, or the bias (up to
// ~0.1 px, smooth in the plate tilt and so in the joint angles) is structure
// no model effect explains. b is kept at x^ through the loop (it changes with
// the parameters far below the detection noise).
Status CorrectCircleBias(const SystemState& baseline, const CalibrationProblemInput& like,
                         std::vector<CaptureObservations>* captures) {
  for (CaptureObservations& capture : *captures) {
    StatusOr<std::vector<ImagePoint>> corrected =
        CorrectCircleCentres(*like.sensor, baseline.intrinsics.data(),
                             CaptureSensorFromWorld(baseline, capture), like.control_points,
                             capture.points);
    if (!corrected.ok()) return corrected.status().WithPrefix(capture.label + ": ");
    capture.points = std::move(corrected).value();
  }
  return Status::Ok();
}

}  // namespace

StatusOr<DatasetDiscovery> DiscoverOnDataset(Dataset* dataset, const HoldoutOptions& holdout,
                                             const DiscoveryOptions& options,
                                             const CameraCalibrationJob& job_in,
                                             const DiscoveryProgress& progress,
                                             PipelineStage* stage) {
  PipelineStage ignored;
  if (stage == nullptr) stage = &ignored;
  *stage = PipelineStage::kInput;
  std::string error;
  if (!holdout.IsValid(&error) || !options.IsValid(&error)) return Status::Error(error);
  Status registered = RegisterEffectLibrary();
  if (!registered.ok()) return registered;
  const auto say = [&](const std::string& line) {
    if (progress) progress(line);
  };
  CameraCalibrationJob job = job_in;
  // Detection first, so that the split sees every capture with points; the
  // detected (raw ellipse) centres get the bias correction in the baseline.
  if (dataset->HasUndetectedImages()) {
    StatusOr<std::unique_ptr<PointTarget>> target = CreateDatasetTarget(*dataset);
    if (!target.ok()) return target.status();
    *stage = PipelineStage::kDetection;
    StatusOr<ImageDetectionSummary> summary = DetectImageCaptures(**target, dataset);
    if (!summary.ok()) return summary.status();
    *stage = PipelineStage::kInput;
    job.correct_pre_extracted = job.correct_pre_extracted || summary->detected > 0;
    say("detection: target found in " + std::to_string(summary->detected) + " of " +
        std::to_string(summary->images) + " images");
  }
  std::vector<int> station_of;
  std::vector<std::pair<size_t, size_t>> where;
  for (size_t l = 0; l < dataset->stations.size(); ++l) {
    for (size_t k = 0; k < dataset->stations[l].captures.size(); ++k) {
      if (dataset->stations[l].captures[k].points.empty()) continue;
      station_of.push_back(static_cast<int>(l));
      where.push_back({l, k});
    }
  }
  if (station_of.empty()) return Status::Error(dataset->path + ": no capture has observed points");
  const std::vector<bool> held_out = HoldoutSplit(station_of, holdout.fraction, holdout.seed);
  DatasetDiscovery out;
  out.info.dataset = dataset->path;
  out.info.holdout = holdout;
  out.info.options = options;
  Dataset fit_dataset = *dataset;
  std::set<std::string> holdout_labels;
  for (size_t j = 0; j < where.size(); ++j) {
    const std::string label = Label(where[j].first, where[j].second);
    if (held_out[j]) {
      Capture& capture = fit_dataset.stations[where[j].first].captures[where[j].second];
      capture.points.clear();
      capture.source = ObservationSource::kPoints;
      holdout_labels.insert(label);
      out.info.holdout_captures.push_back(label);
    } else {
      out.info.fit_captures.push_back(label);
    }
  }
  say("split: " + std::to_string(out.info.fit_captures.size()) + " fit captures, " +
      std::to_string(out.info.holdout_captures.size()) + " held out (seed " +
      std::to_string(holdout.seed) + ")");
  StatusOr<CameraCalibrationRun> run = RunCameraCalibration(&fit_dataset, job, stage);
  if (!run.ok()) return Status::Error("baseline: " + run.message());
  out.sensor = std::move(run->sensor);
  out.fit = FitInput(*run);
  out.fit.sensor = out.sensor.get();
  for (CaptureObservations& capture : CapturesFromDataset(*dataset)) {
    if (holdout_labels.count(capture.label)) out.holdout.push_back(std::move(capture));
  }
  out.image_centre_px = ImageCentre(run->input.start);
  // Detected ellipse centres: corrected as the baseline corrected them.
  if (run->bias.has_value() && run->bias->corrected_points > 0 && job.correct_pre_extracted) {
    Status corrected = CorrectCircleBias(run->result.state, out.fit, &out.fit.captures);
    if (corrected.ok()) corrected = CorrectCircleBias(run->result.state, out.fit, &out.holdout);
    if (!corrected.ok()) return Status::Error("circle-centre bias: " + corrected.message());
    say("circle-centre bias removed from the fit and held-out captures at the baseline solution");
  }
  StatusOr<DiscoveryReport> report =
      DiscoverModelGaps(out.fit, out.holdout, out.image_centre_px, options, progress);
  if (!report.ok()) return report.status();
  out.report = std::move(report).value();
  if (holdout.folds > 1) {
    CalibrationProblemInput all = out.fit;
    for (const CaptureObservations& capture : out.holdout) all.captures.push_back(capture);
    StatusOr<double> base = CrossValidatedRms(all, holdout.folds, holdout.seed, options.calibration);
    if (!base.ok()) return base.status();
    all.start = out.report.final_result.state;
    all.estimated = out.report.final_result.estimated_names;
    StatusOr<double> final_rms = CrossValidatedRms(all, holdout.folds, holdout.seed, options.calibration);
    if (!final_rms.ok()) return final_rms.status();
    out.info.cv_rms_baseline_px = *base;
    out.info.cv_rms_final_px = *final_rms;
    say("cross-validated RMS (" + std::to_string(holdout.folds) + " folds): " +
        std::to_string(*base) + " -> " + std::to_string(*final_rms) + " px");
  }
  *stage = PipelineStage::kDone;
  return out;
}

StatusOr<double> CrossValidatedRms(const CalibrationProblemInput& input, int folds,
                                   std::uint64_t seed, const CalibrationOptions& options) {
  std::vector<int> station_of;
  for (const CaptureObservations& capture : input.captures) station_of.push_back(capture.station);
  const std::vector<int> fold = AssignFolds(station_of, folds, seed);
  double square_sum = 0.0;
  int points = 0;
  for (int f = 0; f < folds; ++f) {
    CalibrationProblemInput train = input;
    train.captures.clear();
    std::vector<CaptureObservations> test;
    for (size_t j = 0; j < input.captures.size(); ++j) {
      (fold[j] == f ? test : train.captures).push_back(input.captures[j]);
    }
    if (test.empty()) continue;
    StatusOr<CalibrationResult> result = Calibrate(train, options);
    if (!result.ok()) return Status::Error("cross-validation fold " + std::to_string(f) + ": " + result.message());
    StatusOr<double> rms = PredictionRms(train, test, result->state);
    if (!rms.ok()) return rms.status();
    int n = 0;
    for (const CaptureObservations& capture : test) n += static_cast<int>(capture.points.size());
    square_sum += *rms * *rms * n;
    points += n;
  }
  return points > 0 ? std::sqrt(square_sum / points) : 0.0;
}

StatusOr<double> Noncentrality(const CalibrationProblemInput& input,
                               const Eigen::Vector2d& image_centre_px,
                               const std::map<std::string, double>& values, double sigma_px) {
  SystemState all = input.start;
  Status enabled = EnableEffectLibrary(image_centre_px, &all, input.HandEyeOnly());
  if (!enabled.ok()) return enabled;
  CalibrationProblemInput copy = input;
  copy.start = all;
  AdjustmentProblem problem(&all);
  Status status = problem.SetEstimated(input.estimated);
  if (!status.ok()) return status;
  std::vector<std::string> notes;
  status = AddReprojectionTerms(copy, &problem, &notes);
  if (!status.ok()) return status;
  status = problem.Finalize();
  if (!status.ok()) return status;
  const ScoreTester tester(problem.Linearize(1, true), problem.ParameterNames(), problem.Redundancy());
  std::vector<std::string> names;
  Eigen::VectorXd p(static_cast<int>(values.size()));
  for (const auto& [name, value] : values) {
    p(static_cast<int>(names.size())) = value;
    names.push_back(name);
  }
  return tester.ProjectedQuadratic(names, p) / (sigma_px * sigma_px);
}

}  // namespace robocal
