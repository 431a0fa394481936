#include "robocal/truth_io.h"

#include <nlohmann/json.hpp>

#include "json_node.h"
#include "robocal/file_io.h"
#include "robocal/joint_coupling.h"
#include "robocal/parameter_blocks.h"
#include "robocal/parameter_name.h"

namespace robocal {
namespace {

using internal::JsonNode;

Status ReadParameters(const JsonNode& root, std::vector<NamedValue>* values) {
  return root.Field("parameters").ReadObjectArray(
      "an array of parameter objects {name, value, unit}", "an object {name, value, unit}",
      [values](const JsonNode& item) {
        NamedValue value;
        ROBOCAL_RETURN_IF_ERROR(item.Field("name").ReadString(&value.name));
        ROBOCAL_RETURN_IF_ERROR(item.Field("value").ReadNumber(&value.value));
        if (item.Has("unit") && item.Field("unit").IsString()) {
          value.unit = item.Field("unit").Value().get<std::string>();
        }
        values->push_back(value);
        return Status::Ok();
      });
}

}  // namespace

std::string TruthJson(const Simulation& simulation, const Scenario& scenario,
                      const std::vector<std::string>& dataset_fingerprints) {
  nlohmann::json root;
  root["format"] = "robocal-truth";
  root["version"] = 1;
  root["scenario"] = simulation.scenario_name;
  root["seed"] = simulation.seed;
  if (!dataset_fingerprints.empty()) root["dataset_fingerprints"] = dataset_fingerprints;
  if (scenario.surface_target) {
    root["noise_mm"] = simulation.noise_m * 1e3;
  } else {
    root["noise_px"] = simulation.noise_px;
  }
  root["error_factor"] = simulation.error_factor;
  root["fixed_at"] = FixedAtName(simulation.fixed_at);
  root["fixed_parameters"] = simulation.fixed_parameters;
  root["folded_into_dataset_robot"] = simulation.folded_parameters;
  root["evaluation"] = {{"distance_m", scenario.evaluation_distance},
                        {"poses", scenario.evaluation_poses}};
  nlohmann::json parameters = nlohmann::json::array();
  for (const NamedValue& value : FlattenState(simulation.truth)) {
    parameters.push_back({{"name", value.name}, {"value", value.value}, {"unit", value.unit}});
  }
  root["parameters"] = parameters;
  nlohmann::json captures = nlohmann::json::array();
  for (const SimulatedCapture& capture : simulation.captures) {
    std::vector<double> joints_deg;
    // The readings, as in the dataset (the joint angles without coupling).
    for (double r : ReadingsFromJointAngles(simulation.truth.robot, capture.joints)) {
      joints_deg.push_back(r * 180.0 / M_PI);
    }
    captures.push_back({{"station", capture.station},
                        {"joints_deg", joints_deg},
                        {"tilt_deg", capture.tilt * 180.0 / M_PI},
                        {"visible_fraction", capture.visible_fraction}});
    if (scenario.surface_target) {
      // The true sensor pose, for checks of matching and scans (T_s_w, eq. 1).
      const Pose6d pose = PoseFromRigid(capture.T_s_w);
      captures.back()["cloud_points"] = capture.cloud_points;
      captures.back()["T_s_w"] = {
          {"translation_mm", {pose(0) * 1e3, pose(1) * 1e3, pose(2) * 1e3}},
          {"rotation_deg", {pose(3) * 180.0 / M_PI, pose(4) * 180.0 / M_PI, pose(5) * 180.0 / M_PI}}};
    }
  }
  root["captures"] = captures;
  return root.dump(2) + "\n";
}

Status SaveTruth(const Simulation& simulation, const Scenario& scenario, const std::string& path,
                 const std::vector<std::string>& dataset_fingerprints) {
  return WriteFileAtomically(path, TruthJson(simulation, scenario, dataset_fingerprints));
}

StatusOr<TruthInfo> LoadTruth(const std::string& path) {
  StatusOr<nlohmann::json> document = internal::ParseJsonFile(path);
  ROBOCAL_RETURN_IF_ERROR(document.status());
  const JsonNode root = JsonNode::Root(*document, path);
  if (!root.IsObject()) return root.Expected("a truth.json object");
  TruthInfo truth;
  ROBOCAL_RETURN_IF_ERROR(ReadParameters(root, &truth.parameters));
  if (root.Has("noise_px")) ROBOCAL_RETURN_IF_ERROR(root.Field("noise_px").ReadNumber(&truth.noise_px));
  if (root.Has("error_factor")) {
    ROBOCAL_RETURN_IF_ERROR(root.Field("error_factor").ReadNumber(&truth.error_factor));
  }
  if (root.Has("seed")) {
    double seed = 0.0;
    ROBOCAL_RETURN_IF_ERROR(root.Field("seed").ReadNumber(&seed));
    truth.seed = static_cast<std::uint64_t>(seed);
  }
  if (root.Has("fixed_at")) ROBOCAL_RETURN_IF_ERROR(root.Field("fixed_at").ReadString(&truth.fixed_at));
  if (root.Has("fixed_parameters")) {
    ROBOCAL_RETURN_IF_ERROR(root.Field("fixed_parameters").ReadStringList(&truth.fixed_parameters));
  }
  const JsonNode evaluation = root.Field("evaluation");
  if (evaluation.Exists()) {
    ROBOCAL_RETURN_IF_ERROR(
        evaluation.Field("distance_m").ReadPositiveNumber(&truth.evaluation_distance));
    ROBOCAL_RETURN_IF_ERROR(evaluation.Field("poses").ReadPositiveInt(&truth.evaluation_poses));
  }
  return truth;
}

StatusOr<std::vector<NamedValue>> LoadParameterValues(const std::string& path) {
  StatusOr<nlohmann::json> document = internal::ParseJsonFile(path);
  ROBOCAL_RETURN_IF_ERROR(document.status());
  std::vector<NamedValue> values;
  ROBOCAL_RETURN_IF_ERROR(ReadParameters(JsonNode::Root(*document, path), &values));
  return values;
}

Status ApplyNamedValues(const std::vector<NamedValue>& values, const std::string& file,
                        SystemState* state) {
  for (size_t k = 0; k < values.size(); ++k) {
    // A value of a registered model extension (e.g. an effect injected by the
    // simulator) enables its block first.
    ParameterName parsed;
    if (FindNamedValue(values[k].name, state) == nullptr &&
        ParseParameterName(values[k].name, &parsed) &&
        dynamic_cast<const ExtensionBlockKind*>(ParameterBlockRegistry::Global().Find(parsed.kind)) != nullptr) {
      ROBOCAL_RETURN_IF_ERROR(EnableExtensionBlock(parsed.kind, state));
    }
    const Status status = SetNamedValue(values[k].name, values[k].value, state);
    if (!status.ok()) {
      return internal::JsonError(file, "parameters[" + std::to_string(k) + "].name",
                                 status.message());
    }
  }
  return Status::Ok();
}

}  // namespace robocal
