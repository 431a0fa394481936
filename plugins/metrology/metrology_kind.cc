// The external-metrology kind's entry in the sensor-kind registry
// (robocal/sensor_kind_registry.h): `robocal simulate`, `calibrate`,
// `evaluate`, `discover` and `import metrology-csv` hand a "robocal-metrology"
// dataset or a "robocal-metrology-scenario" here; the commands check and
// write the outputs.
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <map>
#include <sstream>

#include "metrology_calibration.h"
#include "metrology_csv.h"
#include "metrology_dataset.h"
#include "metrology_discovery.h"
#include "metrology_evaluation.h"
#include "metrology_figure.h"
#include "metrology_gross_errors.h"
#include "metrology_simulation.h"
#include "robocal/discovery_io.h"
#include "robocal/effect_library.h"
#include "robocal/fingerprint.h"
#include "robocal/result_io.h"
#include "robocal/sensor_kind_registry.h"

namespace robocal::metrology {
namespace {

std::string Format(const char* format, ...) {
  char buffer[512];
  va_list arguments;
  va_start(arguments, format);
  std::vsnprintf(buffer, sizeof(buffer), format, arguments);
  va_end(arguments);
  return buffer;
}

std::vector<std::string> CalibrationLines(const MetrologyCalibration& calibration,
                                          const MetrologyDataset& dataset) {
  const CalibrationResult& result = calibration.result;
  std::vector<std::string> lines = {
      Format("%-22s %16s %12s %-4s %12s", "parameter", "value", "std", "unit", "T")};
  for (const ParameterEstimate& p : result.parameters) {
    if (!p.estimated) continue;
    const bool metres = p.unit == "m";
    const double scale = metres ? 1e3 : (p.unit == "rad" ? 180.0 / M_PI : 1.0);
    lines.push_back(Format("%-22s %16.6f %12.6f %-4s %12.4g", p.name.c_str(), p.value * scale,
                           p.std * scale, metres ? "mm" : (p.unit == "rad" ? "deg" : p.unit.c_str()),
                           p.T));
  }
  std::string summary = Format(
      "%zu captures, %d observation rows, %d unknowns, redundancy %d; sigma0 = %.4f (1 = the "
      "stated sigma), RMS position error %.4f mm",
      dataset.captures.size(), result.num_observations, result.num_unknowns, result.redundancy,
      result.sigma0, calibration.rms_position_m * 1e3);
  if (dataset.sensor.kind == MetrologyKind::kTracker6Dof) {
    summary += Format(", RMS rotation error %.5f deg", calibration.rms_rotation_rad * 180.0 / M_PI);
  }
  lines.push_back(summary);
  return lines;
}

// An --inject item of a metrology scenario: an extension in the truth only,
// "KIND=v1,v2,..." (e.g. joint_elastic=0,2e-5,0,0,0,0).
Status ParseHidden(const std::string& text, std::map<std::string, std::vector<double>>* hidden) {
  const size_t equals = text.find('=');
  if (equals == std::string::npos || equals == 0) {
    return Status::Error("--inject: expected KIND=v1,v2,... for a metrology scenario, got \"" +
                         text + "\"");
  }
  std::vector<double> values;
  std::stringstream stream(text.substr(equals + 1));
  std::string item;
  while (std::getline(stream, item, ',')) {
    char* end = nullptr;
    const double value = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !std::isfinite(value)) {
      return Status::Error("--inject " + text + ": expected numbers, got \"" + item + "\"");
    }
    values.push_back(value);
  }
  (*hidden)[text.substr(0, equals)] = values;
  return Status::Ok();
}

StatusOr<KindSimulation> Simulate(const KindSimulateRequest& request) {
  const StatusOr<MetrologyScenario> scenario = LoadMetrologyScenario(request.scenario_path);
  if (!scenario.ok()) return scenario.status();
  MetrologySimulationOptions options;
  options.seed = request.seed;
  options.noise_factor = request.noise_factor;
  options.error_factor = request.error_factor;
  if (request.poses) {
    if (*request.poses < 3) {
      return Status::Error("--poses: expected at least 3 captures per station for a metrology "
                           "scenario, got " + std::to_string(*request.poses));
    }
    options.captures_per_station = *request.poses;
  }
  if (!request.inject.empty()) ROBOCAL_RETURN_IF_ERROR(RegisterEffectLibrary());
  for (const std::string& item : request.inject) {
    ROBOCAL_RETURN_IF_ERROR(ParseHidden(item, &options.hidden_extensions));
  }
  const StatusOr<MetrologySimulation> simulation = SimulateMetrology(*scenario, options);
  if (!simulation.ok()) return simulation.status();
  CalibrationResult truth;
  truth.state = simulation->truth;
  for (const NamedValue& value : FlattenState(simulation->truth)) {
    ParameterEstimate estimate;
    estimate.name = value.name;
    estimate.value = value.value;
    estimate.unit = value.unit;
    truth.parameters.push_back(estimate);
  }
  KindSimulation out;
  const std::string dataset_json = MetrologyDatasetJson(simulation->dataset);
  // truth.json names its dataset by the fingerprint calibrate records.
  truth.dataset_fingerprint = FingerprintOfContents({dataset_json});
  out.files = {{"dataset.json", dataset_json},
               {"holdout.json", MetrologyDatasetJson(simulation->holdout)},
               {"truth.json", CalibrationResultJson(truth, request.out + "/dataset.json")}};
  out.lines.push_back("simulated " + scenario->name + " (" + KindName(scenario->sensor.kind) +
                      "): " + std::to_string(simulation->dataset.captures.size()) + " captures, " +
                      std::to_string(simulation->holdout.captures.size()) + " held out; wrote " +
                      request.out + "/{dataset,holdout,truth}.json");
  return out;
}

StatusOr<std::vector<std::string>> Validate(const std::string& path) {
  const StatusOr<MetrologyDataset> dataset = LoadMetrologyDataset(path);
  if (!dataset.ok()) return dataset.status();
  const StatusOr<SystemState> start = MetrologyStartState(*dataset);
  if (!start.ok()) return start.status();
  const StatusOr<std::vector<std::string>> estimated =
      MetrologyEstimatedNames(*dataset, *start, {}, {});
  if (!estimated.ok()) return estimated.status();
  return std::vector<std::string>{
      path + ": a valid " + kMetrologyFormatName + " dataset, format version " +
          std::to_string(kMetrologyFormatVersion),
      "  robot:    " + dataset->robot.name + ", " + std::to_string(dataset->robot.NumJoints()) +
          " joints",
      "  sensor:   metrology, " + KindName(dataset->sensor.kind),
      "  captures: " + std::to_string(dataset->captures.size()) + " (" +
          std::to_string(dataset->NumObservations()) +
          (dataset->sensor.kind == MetrologyKind::kTrackerPoints ? " reflector positions"
                                                                 : " poses") +
          ") at " + std::to_string(dataset->NumStations()) + " station(s)",
      "  estimated: " + std::to_string(estimated->size()) + " parameters by default"};
}

StatusOr<KindCalibration> Calibrate(const std::string& path, const CalibrationJob& job,
                                    PipelineStage* stage) {
  *stage = PipelineStage::kInput;
  const StatusOr<MetrologyDataset> dataset = LoadMetrologyDataset(path);
  if (!dataset.ok()) return dataset.status();
  const StatusOr<MetrologyProblemInput> input = MetrologyProblemOf(*dataset, job.fix, job.free);
  if (!input.ok()) return input.status();
  *stage = PipelineStage::kAdjustment;
  StatusOr<MetrologyCalibration> calibration =
      CalibrateMetrologyScreened(*input, job.adjustment, job.outlier_rejection);
  if (!calibration.ok()) return calibration.status();
  *stage = PipelineStage::kDone;
  KindCalibration out;
  out.lines = CalibrationLines(*calibration, *dataset);
  out.result = std::move(calibration->result);
  out.result.dataset_fingerprint = job.dataset_fingerprint;
  return out;
}

StatusOr<KindEvaluation> Evaluate(const KindEvaluateRequest& request, PipelineStage* stage) {
  *stage = PipelineStage::kInput;
  const StatusOr<MetrologyDataset> dataset = LoadMetrologyDataset(request.dataset);
  if (!dataset.ok()) return dataset.status();
  MetrologyDataset fit = *dataset, holdout;
  if (!request.holdout.empty()) {
    StatusOr<MetrologyDataset> loaded = LoadMetrologyDataset(request.holdout);
    if (!loaded.ok()) return loaded.status();
    if (loaded->sensor.kind != dataset->sensor.kind) {
      return Status::Error(request.holdout + ": sensor.kind: expected " +
                           KindName(dataset->sensor.kind) + " as in " + request.dataset);
    }
    holdout = std::move(loaded).value();
  } else {
    if (!request.result.empty()) {
      return Status::Error("evaluate --result of a metrology dataset needs --holdout (a result of "
                           "the whole dataset has seen every capture)");
    }
    constexpr int kHoldoutEvery = 4;
    SplitHoldout(*dataset, kHoldoutEvery, &fit, &holdout);
  }
  SystemState calibrated;
  if (!request.result.empty()) {
    StatusOr<SystemState> state = ReadResultState(request.result);
    if (!state.ok()) return state.status();
    calibrated = std::move(state).value();
  }
  *stage = PipelineStage::kAdjustment;
  if (request.result.empty()) {
    StatusOr<MetrologyProblemInput> input = MetrologyProblemOf(fit, {}, {});
    if (!input.ok()) return input.status();
    StatusOr<MetrologyCalibration> calibration =
        CalibrateMetrologyScreened(*input, AdjustmentOptions{}, OutlierRejectionOptions{});
    if (!calibration.ok()) return calibration.status();
    calibrated = calibration->result.state;
    // The nominal model's poses are fitted to the same inliers.
    fit.captures = InlierCaptures(fit.captures, calibration->result);
  }
  const StatusOr<MetrologyEvaluation> evaluation =
      EvaluateMetrology(fit, holdout, calibrated, AdjustmentOptions{});
  if (!evaluation.ok()) return evaluation.status();
  *stage = PipelineStage::kDone;
  KindEvaluation out;
  out.evaluation_json = MetrologyEvaluationJson(*evaluation);
  out.lines = {Format("%zu fit captures, %zu held out", fit.captures.size(), holdout.captures.size()),
               Format("%-12s %12s %12s", "model", "E_RMS [mm]", "E_R [deg]")};
  for (const MetrologyModelScore* score : {&evaluation->nominal, &evaluation->calibrated}) {
    out.lines.push_back(Format("%-12s %12.4f %12.5f", score->model.c_str(), score->E_RMS_m * 1e3,
                               score->E_R_rad * 180.0 / M_PI));
  }
  return out;
}

StatusOr<KindDiscovery> Discover(const KindDiscoverRequest& request, PipelineStage* stage) {
  *stage = PipelineStage::kInput;
  const StatusOr<MetrologyDataset> dataset = LoadMetrologyDataset(request.dataset);
  if (!dataset.ok()) return dataset.status();
  const HoldoutOptions holdout{request.holdout, request.seed, request.folds};
  DiscoveryOptions options;
  if (request.decision_folds >= 0) options.decision_folds = request.decision_folds;
  options.alpha = request.alpha;
  options.min_separability = request.min_separability;
  options.max_iterations = request.max_iterations;
  options.propose_fixing = request.propose_fixing;
  *stage = PipelineStage::kAdjustment;
  // Discovery looks for model errors among the captures calibrate keeps:
  // gross errors (metrology_gross_errors.h) are left out first.
  MetrologyDataset inliers = *dataset;
  {
    const StatusOr<MetrologyProblemInput> input = MetrologyProblemOf(*dataset, {}, {});
    if (!input.ok()) return input.status();
    const StatusOr<MetrologyCalibration> screening =
        CalibrateMetrologyScreened(*input, options.calibration, OutlierRejectionOptions{});
    if (!screening.ok()) return screening.status();
    inliers.captures = InlierCaptures(dataset->captures, screening->result);
    if (request.progress) {
      request.progress("gross errors: " + std::to_string(screening->result.rejected_captures.size()) +
                       " capture(s) and " + std::to_string(screening->result.rejected_points.size()) +
                       " reflector position(s) left out before discovery");
    }
  }
  const StatusOr<MetrologyDiscovery> discovery =
      DiscoverOnMetrologyDataset(inliers, holdout, options, request.progress);
  if (!discovery.ok()) return discovery.status();
  *stage = PipelineStage::kDone;
  const DiscoveryReport& report = discovery->report;
  DiscoveryRunInfo info;
  info.dataset = request.dataset;
  info.holdout = holdout;
  info.fit_captures = discovery->fit_captures;
  info.holdout_captures = discovery->holdout_captures;
  info.options = options;
  KindDiscovery out;
  out.discovery_json = DiscoveryJson(report, info);
  out.final_result = report.final_result;
  std::string named;
  for (const std::string& name : report.named) named += (named.empty() ? "" : ", ") + name;
  out.lines = {"named: " + (named.empty() ? std::string("(none)") : named),
               Format("held-out RMS %.6g -> %.6g (whitened: units of the stated sigma); %s",
                      report.rms_holdout_baseline, report.rms_holdout_final,
                      report.stop_reason.c_str())};
  return out;
}

StatusOr<KindImport> ImportCsv(const KindImportRequest& request) {
  const StatusOr<MetrologyDataset> dataset = ReadMetrologyCsv(request.input, request.robot);
  if (!dataset.ok()) return dataset.status();
  KindImport out;
  out.dataset_text = MetrologyDatasetJson(*dataset);
  out.lines = {"imported " + std::to_string(dataset->captures.size()) + " captures (" +
               std::to_string(dataset->NumObservations()) + " " +
               (dataset->sensor.kind == MetrologyKind::kTrackerPoints ? "reflector positions"
                                                                      : "poses") +
               ", " + std::to_string(dataset->NumStations()) + " station(s)) into " +
               request.output};
  return out;
}

StatusOr<KindReport> Report(const std::string& result_path, const std::string& dataset_path) {
  const StatusOr<MetrologyDataset> dataset = LoadMetrologyDataset(dataset_path);
  if (!dataset.ok()) return dataset.status();
  StatusOr<CalibrationResult> result = ReadCalibrationResult(result_path);
  if (!result.ok()) return result.status();
  MetrologyCalibration calibration;
  calibration.result = std::move(result).value();
  ROBOCAL_RETURN_IF_ERROR(SetScreenedResiduals(dataset->captures, dataset->sensor, &calibration)
                              .WithPrefix(result_path + ": "));
  const bool points = dataset->sensor.kind == MetrologyKind::kTrackerPoints;
  KindReport report;
  for (const MetrologyCapture& capture : dataset->captures) {
    report.captures.push_back({capture.station, capture.joints});
  }
  report.figures = {
      {"residuals_per_capture.svg",
       points ? "Reflector position residuals per capture" : "Body pose residuals per capture",
       "The residual of every observation at the estimate, one column per capture in dataset "
       "order (colour: reflector); observations the gross-error test rejected are grey crosses, "
       "outside the dashed RMS. A capture far above the others holds a wrong joint reading or a "
       "bumped reflector; a trend over the captures is a model error (robocal discover).",
       ResidualFigureSvg(calibration, *dataset)}};
  return report;
}

SensorKindEntry MetrologyKindEntry() {
  SensorKindEntry kind;
  kind.name = "metrology";
  kind.dataset_format = kMetrologyFormatName;
  kind.scenario_format = kMetrologyScenarioFormatName;
  kind.scenario_folder = MetrologyScenarioFolder();
  kind.help_examples = {
      "robocal simulate --scenario metrology_tracker --out met",
      "robocal calibrate met/dataset.json -o met/result.json",
      "robocal evaluate met/dataset.json --result met/result.json --holdout met/holdout.json -o met/evaluation.json",
      "robocal import metrology-csv cell.csv -o met/dataset.json"};
  kind.validate = Validate;
  kind.simulate = Simulate;
  kind.calibrate = Calibrate;
  kind.evaluate = Evaluate;
  kind.discover = Discover;
  kind.report = Report;
  kind.importers = {{"metrology-csv",
                     "a plain CSV of joint readings and laser / 6-DOF tracker measurements "
                     "(docs/dataset-format.md \"Metrology CSV\"; --robot overrides its robot)",
                     ImportCsv}};
  return kind;
}

}  // namespace

ROBOCAL_REGISTER_SENSOR_KIND(MetrologyKindEntry);

}  // namespace robocal::metrology
