// robocal evaluate plan | retarget | score (docs/evaluation.md "Real robot"):
// the metrics of paper Section 7.1 on a real robot, in three stages around
// the two image acquisitions the user makes:
//   plan      step 4:    random flange poses T_b_t1 with the plate in view,
//                        q1 = IK_M(T_b_t1) for each model M       -> plan.json
//   retarget  steps 5-7: the image at q1 -> T_s1_w (PnP with i_M),
//                        T_b_w = FK_M(q1) T_t_s T_s1_w, q2 = IK_M(T_b_w T_w_s2 T_s_t)
//                                                                  -> plan2.json
//   score     steps 8-10: the image at q2 -> E_RMS (eq. 41), E_T, E_R  -> evaluation.json
// The per-step maths is libcal's evaluation.h, shared with the simulated path.
#include <filesystem>
#include <iostream>

#include <nlohmann/json.hpp>

#include "cli_common.h"
#include "evaluation_plan.h"
#include "robocal/evaluation.h"

namespace robocal::cli {
namespace {

namespace fs = std::filesystem;

struct PlanArguments {
  std::string dataset;
  std::string result;
  std::string out;
  int poses = 10;
  double distance_m = 0.5;
  std::uint64_t seed = 1;
  std::string model = "both";
};

struct StageArguments {
  std::string plan;
  std::string images;
  std::string out;
};

std::string ImageStem(const std::string& model, size_t pose) {
  char number[24];
  std::snprintf(number, sizeof(number), "%02zu", pose + 1);
  return model + "_pose" + number;
}

std::string TargetField(const std::string& plan_file, size_t m, size_t j) {
  return plan_file + " models[" + std::to_string(m) + "].targets[" + std::to_string(j) + "]";
}

bool HasNominal(const EvaluationPlan& plan) {
  for (const PlanModel& model : plan.models) {
    if (model.name == "nominal") return true;
  }
  return false;
}

void RequireDirectory(const std::string& dir) {
  if (!fs::is_directory(dir)) {
    throw CommandError(kExitBadInput, dir + ": --images: expected a directory of recorded images");
  }
}

// Step 4 for each model, on flange poses drawn with the calibrated model (the
// truth is unknown) and shared by the models.
void RunPlan(const PlanArguments& arguments) {
  CheckOutput(arguments.out, {arguments.dataset, arguments.result});
  const EvaluationCell cell =
      LoadEvaluationCell(arguments.dataset, arguments.result, arguments.model != "calibrated");
  EvaluationOptions options;
  options.poses = arguments.poses;
  options.distance = arguments.distance_m;
  options.seed = arguments.seed;
  options.sampling.printed_side = cell.printed_side;
  const std::vector<Rigid3d> flange_poses =
      ValueOrThrow(DrawEvaluationPoses(cell.calibrated, *cell.sensor, cell.points, options), kExitFailure);
  EvaluationPlan plan;
  plan.dataset = fs::absolute(arguments.dataset).string();
  plan.result = fs::absolute(arguments.result).string();
  plan.distance_m = arguments.distance_m;
  plan.seed = arguments.seed;
  std::vector<std::string> names;
  if (arguments.model != "nominal") names.push_back("calibrated");
  if (arguments.model != "calibrated") names.push_back("nominal");
  for (const std::string& name : names) {
    const SystemState state = ModelState(cell, name);
    PlanModel model;
    model.name = name;
    for (size_t j = 0; j < flange_poses.size(); ++j) {
      StatusOr<std::vector<double>> q1 = StartJoints(state, flange_poses[j], arguments.seed, static_cast<int>(j));
      if (!q1.ok()) {
        throw CommandError(kExitFailure, "evaluate plan: " + name + " pose " + std::to_string(j + 1) +
                                             ": " + q1.message());
      }
      model.targets.push_back({ImageStem(name, j), *q1, {}, {}});
    }
    plan.models.push_back(model);
  }
  ThrowIfError(WriteFileAtomically(arguments.out,
                                   EvaluationPlanJson(plan, cell.dataset.robot,
                                                      "move the robot to each joints_start_deg, record "
                                                      "one image named <image>.png in a folder, then run "
                                                      "robocal evaluate retarget")),
               kExitFailure);
  std::cout << "robocal evaluate plan: " << flange_poses.size() << " poses x " << names.size()
            << " model(s), wrote " << arguments.out << "\n";
}

// What a stage of the real-cell evaluation starts from: the plan, which must
// be at `stage` (written by `previous`), its cell and the reference pose T_s2_w.
struct StageInput {
  EvaluationPlan plan;
  EvaluationCell cell;
  Rigid3d T_s2_w;
};

StageInput LoadStage(const StageArguments& arguments, const std::string& stage,
                     const std::string& previous) {
  CheckOutput(arguments.out, {arguments.plan});
  EvaluationPlan plan = ReadEvaluationPlan(arguments.plan);
  CheckOutput(arguments.out, {arguments.plan, plan.dataset, plan.result});
  if (plan.stage != stage) {
    throw CommandError(kExitBadInput, arguments.plan + ": stage: expected \"" + stage +
                                          "\" (a plan of `" + previous + "`), found \"" +
                                          plan.stage + "\"");
  }
  RequireDirectory(arguments.images);
  EvaluationCell cell = LoadEvaluationCell(plan.dataset, plan.result, HasNominal(plan));
  ToJointAngles(cell.dataset.robot, arguments.plan, &plan);
  const Rigid3d T_s2_w = ReferencePose(cell.points, plan.distance_m, cell.printed_side);
  return {std::move(plan), std::move(cell), T_s2_w};
}

// Steps 5-7 from the images recorded at q1.
void RunRetarget(const StageArguments& arguments) {
  StageInput input = LoadStage(arguments, "step4", "robocal evaluate plan");
  EvaluationPlan& plan = input.plan;
  const EvaluationCell& cell = input.cell;
  const Rigid3d& T_s2_w = input.T_s2_w;
  int retargeted = 0, skipped = 0;
  for (size_t m = 0; m < plan.models.size(); ++m) {
    const SystemState state = ModelState(cell, plan.models[m].name);
    for (size_t j = 0; j < plan.models[m].targets.size(); ++j) {
      PlanTarget& target = plan.models[m].targets[j];
      if (target.joints_start.size() != state.robot.joints.size()) {
        throw CommandError(kExitBadInput, TargetField(arguments.plan, m, j) +
                                              ".joints_start_deg: expected " +
                                              std::to_string(state.robot.joints.size()) + " joints");
      }
      const std::vector<ImagePoint> image1 = LoadRecordedPoints(
          cell, arguments.images, target.image, TargetField(arguments.plan, m, j));
      StatusOr<std::vector<double>> q2 =
          ReferenceJoints(state, *cell.sensor, cell.points, target.joints_start, image1, T_s2_w);
      if (q2.ok()) {
        target.joints_reference = *q2;
        ++retargeted;
      } else {
        target.skipped = q2.message();
        ++skipped;
      }
    }
  }
  plan.stage = "step7";
  ThrowIfError(WriteFileAtomically(arguments.out,
                                   EvaluationPlanJson(plan, cell.dataset.robot,
                                                      "move the robot to each joints_reference_deg, "
                                                      "record one image named <image>.png in a new "
                                                      "folder, then run robocal evaluate score")),
               kExitFailure);
  std::cout << "robocal evaluate retarget: " << retargeted << " reference target(s), " << skipped
            << " skipped, wrote " << arguments.out << "\n";
}

// Steps 8-10 from the images recorded at q2.
void RunScore(const StageArguments& arguments) {
  const StageInput input = LoadStage(arguments, "step7", "robocal evaluate retarget");
  const EvaluationPlan& plan = input.plan;
  const EvaluationCell& cell = input.cell;
  const Rigid3d& T_s2_w = input.T_s2_w;
  std::vector<ModelEvaluation> evaluations;
  for (size_t m = 0; m < plan.models.size(); ++m) {
    const SystemState state = ModelState(cell, plan.models[m].name);
    ModelEvaluation evaluation;
    evaluation.model = plan.models[m].name;
    const std::vector<ImagePoint> projected = ReferenceProjection(*cell.sensor, state, cell.points, T_s2_w);
    if (projected.size() < 4) {
      throw CommandError(kExitFailure, "evaluate score: the reference pose at d = " +
                                           std::to_string(plan.distance_m) + " m shows fewer than 4 marks");
    }
    for (size_t j = 0; j < plan.models[m].targets.size(); ++j) {
      const PlanTarget& target = plan.models[m].targets[j];
      const std::string label = evaluation.model + " pose " + std::to_string(j + 1) + ": ";
      if (!target.skipped.empty()) {
        evaluation.notes.push_back(label + target.skipped);
        continue;
      }
      const std::vector<ImagePoint> extracted = LoadRecordedPoints(
          cell, arguments.images, target.image, TargetField(arguments.plan, m, j));
      StatusOr<PoseEvaluation> pose =
          ScoreReferenceImage(state, *cell.sensor, cell.points, projected, T_s2_w, extracted);
      if (!pose.ok()) { evaluation.notes.push_back(label + pose.message()); continue; }
      pose->joints_start = target.joints_start;
      pose->joints_reference = target.joints_reference;
      evaluation.poses.push_back(*pose);
    }
    ThrowIfError(AverageEvaluation(&evaluation), kExitFailure);
    evaluations.push_back(evaluation);
  }
  nlohmann::json root;
  root["format"] = "robocal-evaluation";
  root["version"] = 1;
  root["dataset"] = plan.dataset;
  root["result"] = plan.result;
  root["result_fingerprint"] = ResultFileFingerprint(plan.result);
  root["plan"] = fs::absolute(arguments.plan).string();
  root["images"] = fs::absolute(arguments.images).string();
  root["mode"] = "real";
  root["reference"] = {{"distance_m", plan.distance_m}, {"rotation_deg", {0, 0, 0}}};
  root["poses"] = plan.models.front().targets.size();
  root["seed"] = plan.seed;
  nlohmann::json models = nlohmann::json::object();
  std::vector<const ModelEvaluation*> rows;
  const ModelEvaluation* nominal = nullptr;
  const ModelEvaluation* calibrated = nullptr;
  for (const ModelEvaluation& evaluation : evaluations) {
    models[evaluation.model] = ModelEvaluationJson(evaluation);
    rows.push_back(&evaluation);
    (evaluation.model == "nominal" ? nominal : calibrated) = &evaluation;
  }
  root["models"] = models;
  if (nominal != nullptr && calibrated != nullptr) {
    const auto reduction = [](double before, double after) {
      return before > 0.0 ? 1.0 - after / before : 0.0;
    };
    root["reduction"] = {
        {"E_RMS", reduction(nominal->mean_E_RMS_px, calibrated->mean_E_RMS_px)},
        {"E_T", reduction(nominal->mean_E_T_m, calibrated->mean_E_T_m)},
        {"E_R", reduction(nominal->mean_E_R_rad, calibrated->mean_E_R_rad)}};
  }
  ThrowIfError(WriteFileAtomically(arguments.out, root.dump(2) + "\n"), kExitFailure);
  std::cout << "robocal evaluate score: reference at d = " << plan.distance_m << " m\n";
  PrintEvaluationTable(rows);
  std::cout << "  wrote " << arguments.out << "\n";
}

void AddStageOptions(CLI::App* command, const std::shared_ptr<StageArguments>& arguments,
                     const std::string& plan_help, const std::string& out_help) {
  command->add_option("plan", arguments->plan, plan_help)->required();
  command->add_option("--images", arguments->images,
                      "folder of the recorded images <image>.png (or <image>.points.json as "
                      "written by `robocal detect`)")
      ->required();
  command->add_option("-o,--out", arguments->out, out_help + " (- for standard output)")->required();
}

}  // namespace

void AddEvaluateRealSubcommands(CLI::App* evaluate) {
  auto plan_arguments = std::make_shared<PlanArguments>();
  CLI::App* plan = evaluate->add_subcommand(
      "plan", "Real robot, step 4 of paper Section 7.1: joint targets q1 to record images at "
              "(docs/evaluation.md \"Real robot\")");
  plan->add_option("dataset", plan_arguments->dataset, "dataset.json")->required();
  plan->add_option("--result", plan_arguments->result, "result.json")->required();
  plan->add_option("-o,--out", plan_arguments->out, "plan.json (- for standard output)")->required();
  plan->add_option("--poses", plan_arguments->poses,
                   "number of evaluation poses (at most " + std::to_string(kMaxEvaluationPoses) + ")")
      ->check(CLI::Range(1, kMaxEvaluationPoses))->capture_default_str();
  plan->add_option("--distance-m", plan_arguments->distance_m, "reference distance d")
      ->check(kFinitePositiveNumber)->capture_default_str();
  plan->add_option("--seed", plan_arguments->seed, "seed of the evaluation poses")->capture_default_str();
  plan->add_option("--model", plan_arguments->model, "models to score")
      ->check(CLI::IsMember({"calibrated", "nominal", "both"}))->capture_default_str();
  plan->callback([plan_arguments] { RunPlan(*plan_arguments); });

  auto retarget_arguments = std::make_shared<StageArguments>();
  CLI::App* retarget = evaluate->add_subcommand(
      "retarget", "Real robot, steps 5-7: from the images at q1, the joint targets q2 of the "
                  "reference pose");
  AddStageOptions(retarget, retarget_arguments, "plan.json of `evaluate plan`", "plan2.json");
  retarget->callback([retarget_arguments] { RunRetarget(*retarget_arguments); });

  auto score_arguments = std::make_shared<StageArguments>();
  CLI::App* score = evaluate->add_subcommand(
      "score", "Real robot, steps 8-10: E_RMS, E_T, E_R from the images at q2");
  AddStageOptions(score, score_arguments, "plan2.json of `evaluate retarget`", "evaluation.json");
  score->callback([score_arguments] { RunScore(*score_arguments); });
}

}  // namespace robocal::cli
