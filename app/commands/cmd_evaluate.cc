// robocal evaluate (docs/evaluation.md): the metrics of paper Section 7.1
// (E_RMS eq. 41, E_T, E_R) for the nominal and the calibrated model; for a
// dataset of point clouds those of Section 7.2 (eq. 42, evaluate_scans.h).
//
//   robocal evaluate DATASET --result result.json --truth truth.json -o evaluation.json
//       simulated cell: the truth plays the robot and the camera.
//   robocal evaluate DATASET [--result result.json --holdout holdout.json] -o evaluation.json
//       a sensor kind with files of its own (sensor_kind_registry.h): held-out captures.
//   robocal evaluate plan | retarget | score
//       real robot, steps 4 / 5-7 / 8-10 (app/cmd_evaluate_real.cc).
#include <cmath>
#include <iomanip>
#include <iostream>

#include <nlohmann/json.hpp>

#include "cli_common.h"
#include "evaluate_scans.h"
#include "evaluation_plan.h"
#include "robocal/dataset.h"
#include "robocal/evaluation.h"
#include "robocal/fingerprint.h"
#include "robocal/image_observations.h"
#include "robocal/nominal_model.h"
#include "robocal/plugin_context.h"
#include "robocal/run_calibration.h"
#include "robocal/sensor_kind_registry.h"
#include "robocal/simulator.h"
#include "robocal/truth_io.h"

namespace robocal::cli {
namespace {

struct EvaluateArguments {
  std::string dataset;
  std::string result;
  std::string truth;
  std::string nominal_result;
  bool ignore_fingerprint = false;
  std::string out;
  int poses = 0;            // 0: truth.json's, else 10
  double distance_m = 0.0;  // 0: truth.json's, else 0.5
  std::uint64_t seed = 1;
  double noise_px = 0.0;    // on the simulated evaluation images (docs/evaluation.md "Noise")
  bool noisy_scans = false; // 3D cells: the sensor's noise on the evaluation scans
  std::string holdout;      // kinds with files of their own: the held-out captures
  std::vector<std::string> camera_or_scan_options;  // those given (simulated cells only)
};

SystemState StateFromFile(const SystemState& layout, const std::string& file) {
  SystemState state = layout;
  const std::vector<NamedValue> values = ValueOrThrow(LoadParameterValues(file), kExitBadInput);
  ThrowIfError(ApplyNamedValues(values, file, &state), kExitBadInput);
  return state;
}

// A dataset of a sensor kind with files of its own
// (robocal/sensor_kind_registry.h): the calibrated and the nominal model on held-out
// captures of the same cell, no truth needed.
void RunEvaluateKind(const SensorKindEntry& kind, const EvaluateArguments& arguments) {
  if (!arguments.camera_or_scan_options.empty()) {
    throw CommandError(kExitBadInput, "evaluate " + arguments.camera_or_scan_options.front() + ": " +
                                          arguments.dataset + " is a " + kind.name +
                                          " dataset, evaluated on held-out captures; it takes "
                                          "--result, --holdout, -o and --ignore-fingerprint");
  }
  const std::vector<std::string> inputs = {arguments.dataset, arguments.result, arguments.holdout};
  CheckOutput(arguments.out, inputs);
  if (!arguments.result.empty()) {
    CheckDatasetFingerprint(arguments.result, arguments.dataset,
                            ValueOrThrow(FingerprintOfFiles({arguments.dataset}), kExitBadInput),
                            arguments.ignore_fingerprint);
  }
  PipelineStage stage = PipelineStage::kInput;
  const StatusOr<KindEvaluation> evaluation =
      kind.evaluate({arguments.dataset, arguments.result, arguments.holdout}, &stage);
  if (!evaluation.ok()) throw CommandError(ExitCodeOfStage(stage), evaluation.message());
  ThrowIfError(WriteFileAtomically(arguments.out, evaluation->evaluation_json), kExitFailure);
  for (const std::string& line : evaluation->lines) std::cout << line << "\n";
  std::cout << "  wrote " << (IsStandardOutput(arguments.out) ? "standard output" : arguments.out)
            << "\n";
}

void RunEvaluateSimulated(const EvaluateArguments& arguments) {
  if (const SensorKindEntry* kind = FindSensorKindOfDataset(arguments.dataset)) {
    RunEvaluateKind(*kind, arguments);
    return;
  }
  if (!arguments.holdout.empty()) {
    throw CommandError(kExitBadInput, "evaluate --holdout: " + arguments.dataset +
                                          " is a camera or 3D dataset, evaluated against --truth");
  }
  if (arguments.result.empty()) throw CommandError(kExitBadInput, "evaluate: --result is required");
  if (arguments.truth.empty()) {
    throw CommandError(kExitNotImplemented,
                       "evaluate: without --truth the robot is real: run `robocal evaluate plan`, "
                       "`retarget`, `score` "
                       "(docs/evaluation.md \"Real robot\")");
  }
  const std::vector<std::string> named_inputs = {arguments.dataset, arguments.result,
                                                 arguments.truth, arguments.nominal_result};
  CheckOutput(arguments.out, named_inputs);
  Dataset dataset = ValueOrThrow(LoadDataset(arguments.dataset), kExitBadInput);
  std::vector<std::string> inputs = DatasetInputFiles(arguments.dataset, &dataset);
  inputs.insert(inputs.end(), named_inputs.begin(), named_inputs.end());
  CheckOutput(arguments.out, inputs);
  const std::string fingerprint = DatasetFingerprint(dataset);
  CheckDatasetFingerprint(arguments.result, arguments.dataset, fingerprint,
                          arguments.ignore_fingerprint);
  CheckDatasetFingerprint(arguments.truth, arguments.dataset, fingerprint,
                          arguments.ignore_fingerprint, dataset.derived_from);
  if (dataset.HandEyeOnly()) {
    throw CommandError(kExitBadInput, arguments.dataset +
                                          ": the evaluation moves the robot by joints; this "
                                          "dataset carries flange poses only");
  }
  if (ValueOrThrow(DatasetSensorKind(dataset), kExitBadInput) == SensorKind::kPointSensor) {
    ScanEvaluateRequest request;
    request.result = arguments.result;
    request.truth = arguments.truth;
    request.nominal_result = arguments.nominal_result;
    request.out = arguments.out;
    request.poses = arguments.poses;
    request.distance_m = arguments.distance_m;
    request.seed = arguments.seed;
    request.noisy_scans = arguments.noisy_scans;
    RunEvaluateSimulatedScans(dataset, request);
    return;
  }
  const std::unique_ptr<ProjectiveSensor> sensor = ValueOrThrow(DatasetCamera(dataset), kExitBadInput);
  const std::vector<ControlPoint> points = ValueOrThrow(DatasetControlPoints(dataset), kExitBadInput);
  const SystemState layout = StateLayoutFor(dataset, *sensor);
  const TruthInfo truth_info = ValueOrThrow(LoadTruth(arguments.truth), kExitBadInput);
  SystemState truth = layout;
  ThrowIfError(ApplyNamedValues(truth_info.parameters, arguments.truth, &truth), kExitBadInput);
  const SystemState calibrated = StateFromFile(layout, arguments.result);

  SystemState nominal;
  if (!arguments.nominal_result.empty()) {
    nominal = StateFromFile(layout, arguments.nominal_result);
    std::fill(nominal.offsets.begin(), nominal.offsets.end(), 0.0);
  } else {
    // The nominal model is fitted to the captures' points: an image-level
    // dataset is detected first, as `robocal calibrate` does.
    if (dataset.HasUndetectedImages()) {
      const std::unique_ptr<PointTarget> target =
          ValueOrThrow(CreateDatasetTarget(dataset), kExitBadInput);
      ValueOrThrow(DetectImageCaptures(*target, &dataset), kExitBadInput);
    }
    const CalibrationResult fit = ValueOrThrow(
        CalibrateNominalModel(dataset, *sensor, points, calibrated), kExitFailure);
    nominal = fit.state;
  }

  EvaluationOptions options;
  options.poses = arguments.poses > 0 ? arguments.poses : truth_info.evaluation_poses;
  options.distance = arguments.distance_m > 0.0 ? arguments.distance_m : truth_info.evaluation_distance;
  options.seed = arguments.seed;
  options.noise_px = arguments.noise_px;
  options.sampling.printed_side = ValueOrThrow(DatasetPrintedSide(dataset), kExitBadInput);
  const std::vector<Rigid3d> flange_poses =
      ValueOrThrow(DrawEvaluationPoses(truth, *sensor, points, options), kExitFailure);
  const ModelEvaluation nominal_eval = ValueOrThrow(
      EvaluateModel("nominal", truth, nominal, *sensor, points, flange_poses, options), kExitFailure);
  const ModelEvaluation calibrated_eval =
      ValueOrThrow(EvaluateModel("calibrated", truth, calibrated, *sensor, points, flange_poses,
                                 options),
                   kExitFailure);

  const auto reduction = [](double before, double after) {
    return before > 0.0 ? 1.0 - after / before : 0.0;
  };
  const nlohmann::json root = {
      {"format", "robocal-evaluation"},
      {"version", 1},
      {"dataset", arguments.dataset},
      {"result", arguments.result},
      {"result_fingerprint", ResultFileFingerprint(arguments.result)},
      {"truth", arguments.truth},
      {"mode", "simulated"},
      {"reference", {{"distance_m", options.distance}, {"rotation_deg", {0, 0, 0}}}},
      {"poses", options.poses},
      {"seed", options.seed},
      {"noise_px", options.noise_px},
      {"models",
       {{"nominal", ModelEvaluationJson(nominal_eval)},
        {"calibrated", ModelEvaluationJson(calibrated_eval)}}},
      {"reduction",
       {{"E_RMS", reduction(nominal_eval.mean_E_RMS_px, calibrated_eval.mean_E_RMS_px)},
        {"E_T", reduction(nominal_eval.mean_E_T_m, calibrated_eval.mean_E_T_m)},
        {"E_R", reduction(nominal_eval.mean_E_R_rad, calibrated_eval.mean_E_R_rad)}}}};
  ThrowIfError(WriteFileAtomically(arguments.out, root.dump(2) + "\n"), kExitFailure);

  std::cout << "robocal evaluate: " << options.poses << " poses, reference at d = "
            << options.distance << " m, noise " << options.noise_px << " px\n";
  PrintEvaluationTable({&nominal_eval, &calibrated_eval});
  std::cout << "  wrote " << arguments.out << "\n";
}

}  // namespace

void AddEvaluateCommand(CLI::App& app) {
  auto arguments = std::make_shared<EvaluateArguments>();
  CLI::App* command = app.add_subcommand(
      "evaluate",
      "Scores the nominal and the calibrated model with the metrics of paper Section 7.1 "
      "(E_RMS, E_T, E_R); simulated cells need --truth (docs/evaluation.md)");
  command->add_option("dataset", arguments->dataset, "dataset.json");
  command->add_option("--result", arguments->result, "result.json of `robocal calibrate`");
  command->add_option("--truth", arguments->truth, "truth.json of `robocal simulate`");
  command->add_flag("--ignore-fingerprint", arguments->ignore_fingerprint,
                    "use a result or truth whose dataset fingerprint is not the dataset's "
                    "(docs/cli.md \"Fingerprints\")");
  command->add_option("--nominal-result", arguments->nominal_result,
                      "result of a hand-eye calibration with nominal kinematics (default: "
                      "computed here)");
  command->add_option("-o,--out", arguments->out, "evaluation.json (- for standard output)");
  command->add_option("--holdout", arguments->holdout,
                      "a dataset of a sensor kind with files of its own: its held-out "
                      "captures (holdout.json of `robocal simulate`); without it the kind holds "
                      "out captures itself and computes --result here");
  command->add_option("--poses", arguments->poses,
                      "evaluation poses (default: truth.json's, 10; at most " +
                          std::to_string(kMaxEvaluationPoses) + ")")
      ->check(CLI::Range(1, kMaxEvaluationPoses));
  command->add_option("--distance-m", arguments->distance_m,
                      "distance d of the reference pose (default: truth.json's, 0.5)")
      ->check(kFinitePositiveNumber);
  command->add_option("--seed", arguments->seed, "seed of the evaluation poses")
      ->capture_default_str();
  command->add_option("--noise-px", arguments->noise_px,
                      "pixel noise on the two simulated evaluation images (default 0: the "
                      "metrics then measure the models, not the noise of the evaluation images)")
      ->check(kFiniteNonNegativeNumber);

  command->add_flag("--noisy-scans", arguments->noisy_scans,
                    "3D cells: add the sensor's noise to the simulated evaluation scans (default: "
                    "noise-free, as --noise-px 0)");

  AddEvaluateRealSubcommands(command);
  command->require_subcommand(0, 1);
  command->callback([arguments, command] {
    if (!command->get_subcommands().empty()) return;
    if (arguments->dataset.empty() || arguments->out.empty()) {
      throw CommandError(kExitBadInput,
                         "evaluate: expected DATASET and -o evaluation.json (see robocal "
                         "evaluate --help)");
    }
    arguments->camera_or_scan_options.clear();
    for (const char* option : {"--truth", "--nominal-result", "--poses", "--distance-m", "--seed",
                               "--noise-px", "--noisy-scans"}) {
      if (command->count(option) > 0) arguments->camera_or_scan_options.push_back(option);
    }
    RunEvaluateSimulated(*arguments);
  });
}

}  // namespace robocal::cli
