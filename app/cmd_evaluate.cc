// robocal evaluate (docs/evaluation.md): the metrics of paper Section 7.1
// (E_RMS eq. 41, E_T, E_R) for the nominal and the calibrated model.
//
//   robocal evaluate DATASET --result result.json --truth truth.json -o evaluation.json
//       simulated cell: the truth plays the robot and the camera.
//   robocal evaluate plan DATASET --result result.json -o plan.json
//       real robot, step 4: the joint targets q1 to move to and record images at.
#include <cmath>
#include <iomanip>
#include <iostream>

#include <nlohmann/json.hpp>

#include "cli_common.h"
#include "robocal/dataset.h"
#include "robocal/evaluation.h"
#include "robocal/model_inverse_kinematics.h"
#include "robocal/nominal_model.h"
#include "robocal/simulator.h"
#include "robocal/truth_io.h"

namespace robocal::cli {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

struct EvaluateArguments {
  std::string dataset;
  std::string result;
  std::string truth;
  std::string nominal_result;
  std::string out;
  int poses = 0;            // 0: truth.json's, else 10
  double distance_m = 0.0;  // 0: truth.json's, else 0.5
  std::uint64_t seed = 1;
  double noise_px = 0.0;    // on the simulated evaluation images (docs/evaluation.md "Noise")
};

std::vector<double> Degrees(const std::vector<double>& radians) {
  std::vector<double> degrees;
  for (double value : radians) degrees.push_back(value * kRadToDeg);
  return degrees;
}

nlohmann::json ModelJson(const ModelEvaluation& evaluation) {
  nlohmann::json per_pose = nlohmann::json::array();
  for (const PoseEvaluation& pose : evaluation.poses) {
    per_pose.push_back({{"E_RMS_px", pose.E_RMS_px},
                        {"E_T_m", pose.E_T_m},
                        {"E_R_rad", pose.E_R_rad},
                        {"num_points", pose.num_points},
                        {"joints_start_deg", Degrees(pose.joints_start)},
                        {"joints_reference_deg", Degrees(pose.joints_reference)}});
  }
  return {{"E_RMS_px", evaluation.mean_E_RMS_px},
          {"E_T_m", evaluation.mean_E_T_m},
          {"E_R_rad", evaluation.mean_E_R_rad},
          {"poses_evaluated", evaluation.poses.size()},
          {"per_pose", per_pose},
          {"notes", evaluation.notes}};
}

SystemState StateFromFile(const SystemState& layout, const std::string& file) {
  SystemState state = layout;
  const std::vector<NamedValue> values = ValueOrThrow(LoadParameterValues(file), kExitBadInput);
  ThrowIfError(ApplyNamedValues(values, file, &state), kExitBadInput);
  return state;
}

void RunEvaluateSimulated(const EvaluateArguments& arguments) {
  if (arguments.result.empty()) throw CommandError(kExitBadInput, "evaluate: --result is required");
  if (arguments.truth.empty()) {
    throw CommandError(kExitNotImplemented,
                       "evaluate: without --truth the robot is real: run `robocal evaluate plan` "
                       "(docs/evaluation.md \"Real robot\")");
  }
  const Dataset dataset = ValueOrThrow(LoadDataset(arguments.dataset), kExitBadInput);
  if (dataset.HandEyeOnly()) {
    throw CommandError(kExitBadInput, arguments.dataset +
                                          ": the evaluation moves the robot by joints; this "
                                          "dataset carries flange poses only");
  }
  const std::unique_ptr<SensorModel> sensor = ValueOrThrow(DatasetSensor(dataset), kExitBadInput);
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

  nlohmann::json root;
  root["format"] = "robocal-evaluation";
  root["version"] = 1;
  root["dataset"] = arguments.dataset;
  root["result"] = arguments.result;
  root["truth"] = arguments.truth;
  root["mode"] = "simulated";
  root["reference"] = {{"distance_m", options.distance}, {"rotation_deg", {0, 0, 0}}};
  root["poses"] = options.poses;
  root["seed"] = options.seed;
  root["noise_px"] = options.noise_px;
  root["models"] = {{"nominal", ModelJson(nominal_eval)}, {"calibrated", ModelJson(calibrated_eval)}};
  const auto reduction = [](double before, double after) {
    return before > 0.0 ? 1.0 - after / before : 0.0;
  };
  root["reduction"] = {
      {"E_RMS", reduction(nominal_eval.mean_E_RMS_px, calibrated_eval.mean_E_RMS_px)},
      {"E_T", reduction(nominal_eval.mean_E_T_m, calibrated_eval.mean_E_T_m)},
      {"E_R", reduction(nominal_eval.mean_E_R_rad, calibrated_eval.mean_E_R_rad)}};
  ThrowIfError(WriteFileAtomically(arguments.out, root.dump(2) + "\n"), kExitFailure);

  std::cout << "robocal evaluate: " << options.poses << " poses, reference at d = "
            << options.distance << " m, noise " << options.noise_px << " px\n"
            << "  model        E_RMS [px]   E_T [mm]   E_R [deg]\n";
  for (const ModelEvaluation* evaluation : {&nominal_eval, &calibrated_eval}) {
    std::cout << "  " << std::left << std::setw(11) << evaluation->model << std::right
              << std::fixed << std::setprecision(4) << std::setw(11) << evaluation->mean_E_RMS_px
              << std::setw(11) << evaluation->mean_E_T_m * 1e3 << std::setw(12)
              << evaluation->mean_E_R_rad * kRadToDeg << "\n";
  }
  std::cout << "  wrote " << arguments.out << "\n";
}

// Real robot, step 4 of Section 7.1: random joint targets q1 with the plate in
// view, from the calibrated model (its world-base pose of station 0).
void RunEvaluatePlan(const EvaluateArguments& arguments) {
  if (arguments.result.empty()) throw CommandError(kExitBadInput, "evaluate plan: --result is required");
  const Dataset dataset = ValueOrThrow(LoadDataset(arguments.dataset), kExitBadInput);
  const std::unique_ptr<SensorModel> sensor = ValueOrThrow(DatasetSensor(dataset), kExitBadInput);
  const std::vector<ControlPoint> points = ValueOrThrow(DatasetControlPoints(dataset), kExitBadInput);
  const SystemState calibrated = StateFromFile(StateLayoutFor(dataset, *sensor), arguments.result);
  EvaluationOptions options;
  options.poses = arguments.poses > 0 ? arguments.poses : 10;
  options.distance = arguments.distance_m > 0.0 ? arguments.distance_m : 0.5;
  options.seed = arguments.seed;
  options.sampling.printed_side = ValueOrThrow(DatasetPrintedSide(dataset), kExitBadInput);
  // The calibrated model stands in for the unknown truth when drawing poses.
  const std::vector<Rigid3d> flange_poses =
      ValueOrThrow(DrawEvaluationPoses(calibrated, *sensor, points, options), kExitFailure);
  nlohmann::json targets = nlohmann::json::array();
  std::mt19937_64 rng(options.seed);
  for (const Rigid3d& T_b_t : flange_poses) {
    const std::vector<double> q1 = ValueOrThrow(
        SolveModelInverseKinematics(calibrated.robot, calibrated.offsets, T_b_t,
                                    RandomJointSeed(calibrated.robot, &rng)),
        kExitFailure);
    targets.push_back({{"joints_deg", Degrees(q1)}});
  }
  const Pose6d reference = PoseFromRigid(ReferencePose(points, options.distance, options.sampling.printed_side));
  nlohmann::json root;
  root["format"] = "robocal-evaluation-plan";
  root["version"] = 1;
  root["dataset"] = arguments.dataset;
  root["result"] = arguments.result;
  root["reference_T_s2_w"] = {{"translation_m", {reference(0), reference(1), reference(2)}},
                              {"rotation_deg", {0, 0, 0}}};
  root["step4_targets"] = targets;
  root["next"] =
      "move the robot to each step4 target, record one image each; the scoring of those images "
      "(steps 5-10) is not implemented yet (docs/evaluation.md)";
  ThrowIfError(WriteFileAtomically(arguments.out, root.dump(2) + "\n"), kExitFailure);
  std::cout << "robocal evaluate plan: wrote " << targets.size() << " joint targets to "
            << arguments.out << "\n";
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
  command->add_option("--nominal-result", arguments->nominal_result,
                      "result of a hand-eye calibration with nominal kinematics (default: "
                      "computed here)");
  command->add_option("-o,--out", arguments->out, "evaluation.json");
  command->add_option("--poses", arguments->poses, "evaluation poses (default: truth.json's, 10)")
      ->check(CLI::PositiveNumber);
  command->add_option("--distance-m", arguments->distance_m,
                      "distance d of the reference pose (default: truth.json's, 0.5)")
      ->check(CLI::PositiveNumber);
  command->add_option("--seed", arguments->seed, "seed of the evaluation poses")
      ->capture_default_str();
  command->add_option("--noise-px", arguments->noise_px,
                      "pixel noise on the two simulated evaluation images (default 0: the "
                      "metrics then measure the models, not the noise of the evaluation images)")
      ->check(CLI::NonNegativeNumber);

  auto plan_arguments = std::make_shared<EvaluateArguments>();
  CLI::App* plan = command->add_subcommand(
      "plan",
      "Real robot, step 4 of paper Section 7.1: writes joint targets to record evaluation "
      "images at (docs/evaluation.md)");
  plan->add_option("dataset", plan_arguments->dataset, "dataset.json")->required();
  plan->add_option("--result", plan_arguments->result, "result.json")->required();
  plan->add_option("-o,--out", plan_arguments->out, "plan.json")->required();
  plan->add_option("--poses", plan_arguments->poses, "number of targets (10)")
      ->check(CLI::PositiveNumber);
  plan->add_option("--distance-m", plan_arguments->distance_m, "reference distance d (0.5)")
      ->check(CLI::PositiveNumber);
  plan->add_option("--seed", plan_arguments->seed, "seed")->capture_default_str();
  plan->callback([plan_arguments] { RunEvaluatePlan(*plan_arguments); });
  command->require_subcommand(0, 1);
  command->callback([arguments, plan] {
    if (plan->parsed()) return;
    if (arguments->dataset.empty() || arguments->out.empty()) {
      throw CommandError(kExitBadInput,
                         "evaluate: expected DATASET and -o evaluation.json (see robocal "
                         "evaluate --help)");
    }
    RunEvaluateSimulated(*arguments);
  });
}

}  // namespace robocal::cli
