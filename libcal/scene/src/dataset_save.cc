// SaveDataset: writes a dataset (robot inline, joints in SI, each capture's
// observation as its `source` says), atomically (docs/dataset-format.md
// "Writing").
#include <filesystem>

#include <nlohmann/json.hpp>

#include "dataset_internal.h"
#include "robocal/file_io.h"
#include "robocal/joint_coupling.h"

namespace robocal {
namespace {

// Keys in the order written (format and version first), not sorted.
using json = nlohmann::ordered_json;

constexpr double kDegree = M_PI / 180.0;

// `file` relative to `folder` when it lies below it, else absolute.
std::string PathForFile(const std::string& file, const std::filesystem::path& folder) {
  const std::filesystem::path relative = std::filesystem::path(file).lexically_relative(folder);
  if (relative.empty() || *relative.begin() == "..") return file;
  return relative.string();
}

using internal::RobotToJson;

// Pretty JSON that stays readable for long point lists: objects one key per
// line, arrays of scalars on one line ([12, 640.5, 512.25]).
void AppendReadable(const json& value, int indent, std::string* out) {
  const std::string pad(static_cast<size_t>(indent) * 2, ' ');
  const std::string inner(static_cast<size_t>(indent + 1) * 2, ' ');
  if (value.is_object() && !value.empty()) {
    *out += "{\n";
    size_t i = 0;
    for (const auto& item : value.items()) {
      *out += inner + json(item.key()).dump() + ": ";
      AppendReadable(item.value(), indent + 1, out);
      *out += (++i < value.size() ? ",\n" : "\n");
    }
    *out += pad + "}";
  } else if (value.is_array() && !value.empty()) {
    bool scalars = true;
    for (const json& element : value) scalars = scalars && !element.is_structured();
    if (scalars) {
      *out += "[";
      for (size_t i = 0; i < value.size(); ++i) {
        *out += (i == 0 ? "" : ", ") + value[i].dump(-1, ' ', false, json::error_handler_t::replace);
      }
      *out += "]";
      return;
    }
    *out += "[\n";
    for (size_t i = 0; i < value.size(); ++i) {
      *out += inner;
      AppendReadable(value[i], indent + 1, out);
      *out += (i + 1 < value.size() ? ",\n" : "\n");
    }
    *out += pad + "]";
  } else {
    *out += value.dump(-1, ' ', false, json::error_handler_t::replace);
  }
}

// The robot in the robot file format, keys in reading order (name, joints;
// per joint type, theta, d, a, alpha, beta).
json RobotToOrderedJson(const RobotModel& robot) {
  const nlohmann::json sorted = RobotToJson(robot);
  const auto ordered = [](const nlohmann::json& object, const std::vector<std::string>& first) {
    json result = json::object();
    for (const std::string& key : first) {
      if (object.contains(key)) result[key] = json(object[key]);
    }
    for (const auto& item : object.items()) {
      if (!result.contains(item.key())) result[item.key()] = json(item.value());
    }
    return result;
  };
  json result = ordered(sorted, {"name", "description"});
  json joints = json::array();
  for (const nlohmann::json& joint : sorted.at("joints")) {
    joints.push_back(ordered(joint, {"type", "theta_deg", "theta", "d", "a", "alpha_deg", "alpha",
                                     "beta_deg", "beta"}));
  }
  result["joints"] = joints;
  return result;
}

json SensorToJson(const SensorConfig& sensor) {
  json object = json::object();
  if (!sensor.config_json.empty()) {
    object = json::parse(sensor.config_json, nullptr, /*allow_exceptions=*/false);
    if (!object.is_object()) object = json::object();
  }
  object["plugin"] = sensor.plugin;
  if (sensor.image_width > 0) object["image_size_px"] = {sensor.image_width, sensor.image_height};
  if (!sensor.distortion.empty()) object["distortion"] = sensor.distortion;
  if (!sensor.start.empty()) {
    json start = json::object();
    for (const auto& [name, value] : sensor.start) start[name] = value;
    object["start"] = start;
  }
  return object;
}

json TargetToJson(const TargetConfig& target, const std::filesystem::path& folder) {
  json object = json::object();
  if (!target.plugin.empty()) object["plugin"] = target.plugin;
  if (!target.definition_file.empty()) {
    object["definition"] = PathForFile(target.definition_file, folder);
  }
  if (!target.control_points.empty()) {
    json points = json::array();
    for (const ControlPoint& p : target.control_points) {
      if (p.radius > 0.0) {
        points.push_back({{"id", p.id}, {"x", p.p_w.x()}, {"y", p.p_w.y()}, {"z", p.p_w.z()},
                          {"radius", p.radius}});
      } else {
        points.push_back({p.id, p.p_w.x(), p.p_w.y(), p.p_w.z()});
      }
    }
    object["control_points"] = points;
  }
  return object;
}

// flange_pose: T_b_t as {tx, ty, tz (m), alpha_deg, beta_deg, gamma_deg} (eq. 1).
json FlangePoseToJson(const Rigid3d& T_b_t) {
  const Pose6d pose = PoseFromRigid(T_b_t);
  return {{"tx", pose[kPoseTx]},
          {"ty", pose[kPoseTy]},
          {"tz", pose[kPoseTz]},
          {"alpha_deg", pose[kPoseAlpha] / kDegree},
          {"beta_deg", pose[kPoseBeta] / kDegree},
          {"gamma_deg", pose[kPoseGamma] / kDegree}};
}

StatusOr<json> CaptureToJson(const Capture& capture, const RobotModel& robot,
                             const std::filesystem::path& folder, const std::string& where) {
  json object = json::object();
  ROBOCAL_CHECK(capture.joints.has_value() != capture.T_b_t.has_value(),
                where << ": exactly one of joints and T_b_t must be set");
  // The controller's readings r (q itself without coupling: bit-exact).
  if (capture.joints) object["joints"] = ReadingsFromJointAngles(robot, *capture.joints);
  if (capture.T_b_t) object["flange_pose"] = FlangePoseToJson(*capture.T_b_t);
  if (capture.time_s) object["time_s"] = *capture.time_s;

  if (capture.source == ObservationSource::kCloud) {
    object["cloud"] = PathForFile(capture.cloud_file, folder);
  } else if (capture.source == ObservationSource::kPoints) {
    json points = json::array();
    for (const ImagePoint& p : capture.points) points.push_back({p.id, p.p_i.x(), p.p_i.y()});
    object["points"] = points;
    if (!capture.point_weights.empty()) {
      if (capture.point_weights.size() != capture.points.size()) {
        return Status::Error(where + ": " + std::to_string(capture.point_weights.size()) +
                             " weights for " + std::to_string(capture.points.size()) + " points");
      }
      object["weights"] = capture.point_weights;
    }
  } else {
    object["image"] = PathForFile(capture.image_file, folder);
  }
  return object;
}

}  // namespace

Status SaveDataset(const Dataset& dataset, const std::string& path) {
  std::error_code ec;
  const std::filesystem::path absolute = std::filesystem::absolute(path, ec).lexically_normal();
  const std::filesystem::path folder = absolute.parent_path();

  json document = json::object();
  document["format"] = kDatasetFormatName;
  document["version"] = kDatasetFormatVersion;
  if (dataset.robot.NumJoints() > 0) document["robot"] = RobotToOrderedJson(dataset.robot);
  document["sensor"] = SensorToJson(dataset.sensor);
  document["target"] = TargetToJson(dataset.target, folder);
  json stations = json::array();
  for (size_t l = 0; l < dataset.stations.size(); ++l) {
    const Station& station = dataset.stations[l];
    json captures = json::array();
    for (size_t k = 0; k < station.captures.size(); ++k) {
      const std::string where = path + ": stations[" + std::to_string(l) + "].captures[" +
                                std::to_string(k) + "]";
      StatusOr<json> capture = CaptureToJson(station.captures[k], dataset.robot, folder, where);
      if (!capture.ok()) return capture.status();
      captures.push_back(*capture);
    }
    json object = json::object();
    if (!station.name.empty()) object["name"] = station.name;
    object["captures"] = captures;
    stations.push_back(object);
  }
  document["stations"] = stations;
  if (!dataset.options.fix.empty() || !dataset.options.free.empty()) {
    json calibration = json::object();
    if (!dataset.options.fix.empty()) calibration["fix"] = dataset.options.fix;
    if (!dataset.options.free.empty()) calibration["free"] = dataset.options.free;
    document["calibration"] = calibration;
  }
  if (!dataset.derived_from.empty()) document["derived_from"] = dataset.derived_from;
  std::string text;
  AppendReadable(document, 0, &text);
  return WriteFileAtomically(path, text + "\n");
}

}  // namespace robocal
