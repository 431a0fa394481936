#include "evaluation_plan.h"

#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>

#include <nlohmann/json.hpp>

#include "cli_common.h"
#include "robocal/file_io.h"
#include "robocal/image_observations.h"
#include "robocal/image_renderer.h"
#include "robocal/joint_coupling.h"
#include "robocal/nominal_model.h"
#include "robocal/plugin_context.h"
#include "robocal/truth_io.h"

namespace robocal::cli {
namespace {

namespace fs = std::filesystem;
constexpr double kDegToRad = M_PI / 180.0;
constexpr double kRadToDeg = 180.0 / M_PI;

[[noreturn]] void BadField(const std::string& file, const std::string& field,
                           const std::string& expected) {
  throw CommandError(kExitBadInput, file + ": " + field + ": expected " + expected);
}

const nlohmann::json& Field(const nlohmann::json& object, const std::string& key,
                            const std::string& file, const std::string& path) {
  if (!object.is_object() || !object.contains(key)) {
    throw CommandError(kExitBadInput, file + ": " + path + key + ": missing");
  }
  return object.at(key);
}

std::string StringField(const nlohmann::json& object, const std::string& key,
                        const std::string& file, const std::string& path) {
  const nlohmann::json& value = Field(object, key, file, path);
  if (!value.is_string()) BadField(file, path + key, "a string");
  return value.get<std::string>();
}

std::vector<double> JointsField(const nlohmann::json& object, const std::string& key,
                                const std::string& file, const std::string& path) {
  const nlohmann::json& value = Field(object, key, file, path);
  if (!value.is_array() || value.empty()) BadField(file, path + key, "an array of joint angles in degrees");
  std::vector<double> radians;
  for (const nlohmann::json& entry : value) {
    if (!entry.is_number()) BadField(file, path + key, "numbers (degrees)");
    radians.push_back(entry.get<double>() * kDegToRad);
  }
  return radians;
}

std::vector<double> Degrees(const std::vector<double>& radians) {
  std::vector<double> degrees;
  for (double value : radians) degrees.push_back(value * kRadToDeg);
  return degrees;
}

}  // namespace

EvaluationPlan ReadEvaluationPlan(const std::string& file) {
  const std::string text = ValueOrThrow(ReadTextFile(file), kExitBadInput);
  nlohmann::json root;
  try {
    root = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw CommandError(kExitBadInput, file + ": not valid JSON: " + e.what());
  }
  if (!root.is_object() || root.value("format", "") != "robocal-evaluation-plan") {
    BadField(file, "format", "\"robocal-evaluation-plan\" (written by `robocal evaluate plan`)");
  }
  if (!root.contains("version") || root["version"] != 2) BadField(file, "version", "2");
  EvaluationPlan plan;
  plan.stage = StringField(root, "stage", file, "");
  if (plan.stage != "step4" && plan.stage != "step7") BadField(file, "stage", "\"step4\" or \"step7\"");
  plan.dataset = StringField(root, "dataset", file, "");
  plan.result = StringField(root, "result", file, "");
  const nlohmann::json& distance = Field(root, "distance_m", file, "");
  if (!distance.is_number() || !(distance.get<double>() > 0.0)) BadField(file, "distance_m", "a positive number");
  plan.distance_m = distance.get<double>();
  const nlohmann::json& seed = Field(root, "seed", file, "");
  if (!seed.is_number_unsigned()) BadField(file, "seed", "a non-negative integer");
  plan.seed = seed.get<std::uint64_t>();
  const nlohmann::json& models = Field(root, "models", file, "");
  if (!models.is_array() || models.empty()) BadField(file, "models", "a non-empty array");
  for (size_t m = 0; m < models.size(); ++m) {
    const std::string path = "models[" + std::to_string(m) + "].";
    PlanModel model;
    model.name = StringField(models[m], "model", file, path);
    if (model.name != "calibrated" && model.name != "nominal") {
      BadField(file, path + "model", "\"calibrated\" or \"nominal\"");
    }
    const nlohmann::json& targets = Field(models[m], "targets", file, path);
    if (!targets.is_array() || targets.empty()) BadField(file, path + "targets", "a non-empty array");
    for (size_t j = 0; j < targets.size(); ++j) {
      const std::string target_path = path + "targets[" + std::to_string(j) + "].";
      PlanTarget target;
      target.image = StringField(targets[j], "image", file, target_path);
      target.joints_start = JointsField(targets[j], "joints_start_deg", file, target_path);
      if (plan.stage == "step7") {
        if (targets[j].contains("skipped")) {
          target.skipped = StringField(targets[j], "skipped", file, target_path);
        } else {
          target.joints_reference = JointsField(targets[j], "joints_reference_deg", file, target_path);
        }
      }
      model.targets.push_back(target);
    }
    plan.models.push_back(model);
  }
  return plan;
}

void ToJointAngles(const RobotModel& robot, const std::string& file, EvaluationPlan* plan) {
  const size_t readings = static_cast<size_t>(robot.NumReadings());
  for (size_t m = 0; m < plan->models.size(); ++m) {
    for (size_t j = 0; j < plan->models[m].targets.size(); ++j) {
      PlanTarget& target = plan->models[m].targets[j];
      const std::string path = "models[" + std::to_string(m) + "].targets[" + std::to_string(j) + "].";
      for (auto [joints, key] : {std::pair{&target.joints_start, "joints_start_deg"},
                                 std::pair{&target.joints_reference, "joints_reference_deg"}}) {
        if (joints->empty()) continue;  // no q2 (step4, or skipped)
        if (joints->size() != readings) {
          BadField(file, path + key,
                   std::to_string(readings) + " joint readings of " + robot.name + " (degrees)");
        }
        *joints = JointAnglesFromReadings(robot, *joints);
      }
    }
  }
}

EvaluationPlan LoadEvaluationPlan(const std::string& file, const RobotModel& robot) {
  EvaluationPlan plan = ReadEvaluationPlan(file);
  ToJointAngles(robot, file, &plan);
  return plan;
}

std::string EvaluationPlanJson(const EvaluationPlan& plan, const RobotModel& robot,
                               const std::string& next_step) {
  const auto readings_deg = [&robot](const std::vector<double>& angles) {
    return Degrees(ReadingsFromJointAngles(robot, angles));
  };
  nlohmann::json models = nlohmann::json::array();
  for (const PlanModel& model : plan.models) {
    nlohmann::json targets = nlohmann::json::array();
    for (const PlanTarget& target : model.targets) {
      nlohmann::json entry = {{"image", target.image},
                              {"joints_start_deg", readings_deg(target.joints_start)}};
      if (plan.stage == "step7") {
        if (!target.skipped.empty()) {
          entry["skipped"] = target.skipped;
        } else {
          entry["joints_reference_deg"] = readings_deg(target.joints_reference);
        }
      }
      targets.push_back(entry);
    }
    models.push_back({{"model", model.name}, {"targets", targets}});
  }
  const nlohmann::json root = {{"format", "robocal-evaluation-plan"},
                               {"version", 2},
                               {"stage", plan.stage},
                               {"dataset", plan.dataset},
                               {"result", plan.result},
                               {"distance_m", plan.distance_m},
                               {"seed", plan.seed},
                               {"models", models},
                               {"next", next_step}};
  return root.dump(2) + "\n";
}

EvaluationCell LoadEvaluationCell(const std::string& dataset_file, const std::string& result_file,
                                  bool fit_nominal) {
  EvaluationCell cell;
  cell.dataset = ValueOrThrow(LoadDataset(dataset_file), kExitBadInput);
  if (cell.dataset.HandEyeOnly()) {
    throw CommandError(kExitBadInput, dataset_file +
                                          ": the evaluation moves the robot by joints; this "
                                          "dataset carries flange poses only");
  }
  cell.sensor = ValueOrThrow(DatasetCamera(cell.dataset), kExitBadInput);
  cell.points = ValueOrThrow(DatasetControlPoints(cell.dataset), kExitBadInput);
  cell.printed_side = ValueOrThrow(DatasetPrintedSide(cell.dataset), kExitBadInput);
  cell.calibrated = StateLayoutFor(cell.dataset, *cell.sensor);
  // The nominal model is fitted to the captures' points: an image-level
  // dataset is detected first, like `robocal calibrate` does (the circle-centre
  // bias is not corrected for this fit).
  if (fit_nominal && cell.dataset.HasUndetectedImages()) {
    const std::unique_ptr<PointTarget> target =
        ValueOrThrow(CreateDatasetTarget(cell.dataset), kExitBadInput);
    ValueOrThrow(DetectImageCaptures(*target, &cell.dataset), kExitBadInput);
  }
  const std::vector<NamedValue> values = ValueOrThrow(LoadParameterValues(result_file), kExitBadInput);
  ThrowIfError(ApplyNamedValues(values, result_file, &cell.calibrated), kExitBadInput);
  return cell;
}

SystemState ModelState(const EvaluationCell& cell, const std::string& name) {
  if (name == "calibrated") return cell.calibrated;
  ROBOCAL_CHECK(name == "nominal", "model " << name);
  return ValueOrThrow(CalibrateNominalModel(cell.dataset, *cell.sensor, cell.points, cell.calibrated),
                      kExitFailure)
      .state;
}

std::vector<ImagePoint> LoadRecordedPoints(const EvaluationCell& cell, const std::string& dir,
                                           const std::string& stem, const std::string& field) {
  const std::string points_file = (fs::path(dir) / (stem + ".points.json")).string();
  if (fs::exists(points_file)) {
    const std::string text = ValueOrThrow(ReadTextFile(points_file), kExitBadInput);
    nlohmann::json root;
    try {
      root = nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception& e) {
      throw CommandError(kExitBadInput, points_file + " (" + field + "): not valid JSON: " + e.what());
    }
    if (!root.is_object() || !root.contains("points") || !root["points"].is_array()) {
      BadField(points_file, "points", "an array of [id, x_px, y_px] (" + field + ")");
    }
    if (root.contains("found") && root["found"] == false) {
      throw CommandError(kExitBadInput, points_file + " (" + field + "): target not found: " +
                                            root.value("message", std::string()));
    }
    std::vector<ImagePoint> points;
    for (size_t k = 0; k < root["points"].size(); ++k) {
      const nlohmann::json& entry = root["points"][k];
      if (!entry.is_array() || entry.size() != 3 || !entry[0].is_number_integer() ||
          !entry[1].is_number() || !entry[2].is_number()) {
        BadField(points_file, "points[" + std::to_string(k) + "]", "[id, x_px, y_px] (" + field + ")");
      }
      ImagePoint point;
      point.id = entry[0].get<int>();
      point.p_i = Eigen::Vector2d(entry[1].get<double>(), entry[2].get<double>());
      points.push_back(point);
    }
    if (points.empty()) {
      throw CommandError(kExitBadInput, points_file + " (" + field + "): target not found: no points");
    }
    return points;
  }
  for (const char* extension : {".png", ".jpg", ".bmp", ".tif"}) {
    const std::string image_file = (fs::path(dir) / (stem + extension)).string();
    if (!fs::exists(image_file)) continue;
    const GrayImage image = ValueOrThrow(ReadGrayImage(image_file), kExitBadInput);
    const std::unique_ptr<PointTarget> target =
        ValueOrThrow(CreateDatasetTarget(cell.dataset), kExitBadInput);
    const Detection detection = target->Detect(image);
    if (!detection.found || detection.points.empty()) {
      throw CommandError(kExitBadInput, image_file + " (" + field + "): target not found: " +
                                            detection.message);
    }
    return detection.points;
  }
  throw CommandError(kExitBadInput, (fs::path(dir) / stem).string() +
                                        ".png (or .points.json, .jpg, .bmp, .tif): missing, the "
                                        "image recorded for " + field);
}

std::string RecordedPointsJson(const std::vector<ImagePoint>& points, const std::string& source) {
  const nlohmann::json header = {{"image", source},
                                 {"found", !points.empty()},
                                 {"message", points.empty() ? "no control point in view" : ""},
                                 {"points_format", "[id, x_px, y_px]"}};
  std::string text = header.dump(1);
  text.pop_back();
  text.back() = ',';
  text += "\n \"points\": [";
  for (size_t i = 0; i < points.size(); ++i) {
    text += (i ? ",\n  " : "\n  ") +
            nlohmann::json({points[i].id, points[i].p_i.x(), points[i].p_i.y()}).dump();
  }
  text += points.empty() ? "]\n}\n" : "\n ]\n}\n";
  return text;
}

nlohmann::json ModelEvaluationJson(const ModelEvaluation& evaluation) {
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

void PrintEvaluationTable(const std::vector<const ModelEvaluation*>& evaluations) {
  std::cout << "  model        E_RMS [px]   E_T [mm]   E_R [deg]\n";
  for (const ModelEvaluation* evaluation : evaluations) {
    std::cout << "  " << std::left << std::setw(11) << evaluation->model << std::right
              << std::fixed << std::setprecision(4) << std::setw(11) << evaluation->mean_E_RMS_px
              << std::setw(11) << evaluation->mean_E_T_m * 1e3 << std::setw(12)
              << evaluation->mean_E_R_rad * kRadToDeg << "\n";
  }
}

}  // namespace robocal::cli
