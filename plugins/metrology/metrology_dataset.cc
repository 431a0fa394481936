#include "metrology_dataset.h"

#include <cmath>
#include <filesystem>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "dataset_internal.h"
#include "json_node.h"
#include "robocal/file_io.h"
#include "robocal/robot_io.h"

namespace robocal::metrology {
namespace {

using internal::JsonNode;
constexpr double kMm = 1e-3;
constexpr double kDeg = M_PI / 180.0;

// joints_deg: revolute joints in degrees, prismatic joints in millimetres
// (as in robocal-dataset); joints: SI.
Status ReadJoints(const JsonNode& node, bool in_degrees, const RobotModel& robot,
                  std::vector<double>* joints) {
  const int n = robot.NumJoints();
  ROBOCAL_RETURN_IF_ERROR(node.ExpectArray("an array of " + std::to_string(n) +
                                               " numbers (robot " + robot.name + " has " +
                                               std::to_string(n) + " joints)",
                                           n));
  std::vector<double> values;
  ROBOCAL_RETURN_IF_ERROR(node.ReadNumberArray(n, &values));
  for (int i = 0; i < n && in_degrees; ++i) {
    values[static_cast<size_t>(i)] = JointFromDegreesOrMm(robot, i, values[static_cast<size_t>(i)]);
  }
  *joints = std::move(values);
  return Status::Ok();
}

Status ReadVector3Mm(const JsonNode& node, Eigen::Vector3d* p) {
  std::vector<double> mm;
  ROBOCAL_RETURN_IF_ERROR(node.ReadNumberArray(3, &mm));
  *p = Eigen::Vector3d(mm[0], mm[1], mm[2]) * kMm;
  return Status::Ok();
}

Status ReadPose(const JsonNode& node, Rigid3d* T_w_s) {
  ROBOCAL_RETURN_IF_ERROR(node.ExpectObject({"t_mm", "q_wxyz"}));
  if (!node.Has("t_mm") || !node.Has("q_wxyz")) {
    return node.Expected("{\"t_mm\": [x, y, z], \"q_wxyz\": [w, x, y, z]}");
  }
  ROBOCAL_RETURN_IF_ERROR(ReadVector3Mm(node.Field("t_mm"), &T_w_s->translation));
  std::vector<double> q;
  ROBOCAL_RETURN_IF_ERROR(node.Field("q_wxyz").ReadNumberArray(4, &q));
  const Eigen::Quaterniond quaternion(q[0], q[1], q[2], q[3]);
  if (std::abs(quaternion.norm() - 1.0) > 1e-6) {
    return node.Field("q_wxyz").Expected("a unit quaternion [w, x, y, z] (norm 1 within 1e-6)");
  }
  T_w_s->rotation = quaternion.normalized().toRotationMatrix();
  return Status::Ok();
}

Status ReadCapture(const JsonNode& node, const MetrologyDataset& dataset, int station,
                   MetrologyCapture* capture) {
  const bool points = dataset.sensor.kind == MetrologyKind::kTrackerPoints;
  ROBOCAL_RETURN_IF_ERROR(
      node.ExpectObject({"joints_deg", "joints", "time_s", points ? "reflectors_mm" : "pose"}));
  capture->station = station;
  capture->label = node.Path();
  if (node.Has("joints_deg") == node.Has("joints")) {
    return node.Expected("exactly one of \"joints_deg\" and \"joints\"");
  }
  const bool in_degrees = node.Has("joints_deg");
  ROBOCAL_RETURN_IF_ERROR(ReadJoints(node.Field(in_degrees ? "joints_deg" : "joints"), in_degrees,
                                     dataset.robot, &capture->joints));
  if (node.Has("time_s")) {
    double time_s = 0.0;
    ROBOCAL_RETURN_IF_ERROR(node.Field("time_s").ReadNumber(&time_s));
    capture->time_s = time_s;
  }
  if (!points) {
    if (!node.Has("pose")) return node.Field("pose").Expected("the measured body pose (tracker_6dof)");
    Rigid3d T_w_s;
    ROBOCAL_RETURN_IF_ERROR(ReadPose(node.Field("pose"), &T_w_s));
    capture->T_w_s = T_w_s;
    return Status::Ok();
  }
  const JsonNode reflectors = node.Field("reflectors_mm");
  if (!reflectors.IsObject() || reflectors.Size() == 0) {
    return reflectors.Expected("an object of reflector positions {\"<name>\": [x, y, z]} (mm)");
  }
  for (const auto& [name, value] : reflectors.Value().items()) {
    const int k = dataset.sensor.ReflectorIndex(name);
    if (k < 0) return reflectors.Field(name).Expected("a reflector named in sensor.reflectors");
    Eigen::Vector3d p_w;
    ROBOCAL_RETURN_IF_ERROR(ReadVector3Mm(reflectors.Field(name), &p_w));
    capture->reflectors.push_back(k);
    capture->p_w.push_back(p_w);
  }
  return Status::Ok();
}

Status ReadStations(const JsonNode& node, MetrologyDataset* dataset) {
  ROBOCAL_RETURN_IF_ERROR(node.ExpectArray("an array of stations {\"name\", \"captures\"}"));
  if (node.Size() == 0) return node.Expected("at least one station");
  for (size_t l = 0; l < node.Size(); ++l) {
    const JsonNode station = node.Element(l);
    ROBOCAL_RETURN_IF_ERROR(station.ExpectObject({"name", "captures"}));
    std::string name = "station " + std::to_string(l);
    if (station.Has("name")) ROBOCAL_RETURN_IF_ERROR(station.Field("name").ReadText(&name));
    dataset->station_names.push_back(name);
    const JsonNode captures = station.Field("captures");
    ROBOCAL_RETURN_IF_ERROR(captures.ExpectArray("an array of captures"));
    for (size_t j = 0; j < captures.Size(); ++j) {
      MetrologyCapture capture;
      ROBOCAL_RETURN_IF_ERROR(
          ReadCapture(captures.Element(j), *dataset, static_cast<int>(l), &capture));
      dataset->captures.push_back(std::move(capture));
    }
  }
  if (dataset->captures.empty()) return node.Expected("at least one capture");
  return Status::Ok();
}

Status ReadStart(const JsonNode& node, std::map<std::string, double>* start) {
  if (!node.IsObject()) return node.Expected("an object of start values by parameter name (SI)");
  for (const auto& [name, value] : node.Value().items()) {
    double number = 0.0;
    ROBOCAL_RETURN_IF_ERROR(node.Field(name).ReadNumber(&number));
    (*start)[name] = number;
  }
  return Status::Ok();
}

nlohmann::json Mm(const Eigen::Vector3d& p) { return {p.x() / kMm, p.y() / kMm, p.z() / kMm}; }

}  // namespace

double JointFromDegreesOrMm(const RobotModel& robot, int i, double value) {
  const bool revolute = robot.joints[static_cast<size_t>(i)].type == JointType::kRevolute;
  return value * (revolute ? kDeg : kMm);
}

int MetrologyDataset::NumObservations() const {
  int count = 0;
  for (const MetrologyCapture& capture : captures) {
    count += capture.T_w_s ? 1 : static_cast<int>(capture.p_w.size());
  }
  return count;
}

StatusOr<MetrologyDataset> MetrologyDatasetFromJsonText(const std::string& text,
                                                        const std::string& path) {
  const nlohmann::json document = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (document.is_discarded()) return Status::Error(path + ": not valid JSON");
  const JsonNode root = JsonNode::Root(document, path);
  if (!root.IsObject()) return root.Expected("a JSON object");
  ROBOCAL_RETURN_IF_ERROR(root.ExpectObject(
      {"format", "version", "description", "robot", "sensor", "start", "calibration", "stations"}));
  std::string format;
  if (!root.Has("format")) return root.Field("format").Expected("\"robocal-metrology\"");
  ROBOCAL_RETURN_IF_ERROR(root.Field("format").ReadChoice({kMetrologyFormatName}, &format));
  int version = 0;
  if (!root.Has("version")) return root.Field("version").Expected("1");
  ROBOCAL_RETURN_IF_ERROR(root.Field("version").ReadInt(&version));
  if (version != kMetrologyFormatVersion) return root.Field("version").Expected("1");

  MetrologyDataset dataset;
  dataset.path = path;
  dataset.base_dir = std::filesystem::path(path).parent_path().string();
  for (const char* key : {"robot", "sensor", "stations"}) {
    if (!root.Has(key)) return root.Field(key).Expected("an entry (required)");
  }
  ROBOCAL_RETURN_IF_ERROR(
      internal::ReadRobotSection(root.Field("robot"), dataset.base_dir, &dataset.robot));
  if (dataset.robot.NumJoints() > kMaxJoints) {
    return root.Field("robot").Expected("a robot of at most " + std::to_string(kMaxJoints) + " joints");
  }
  if (dataset.robot.Coupled()) {
    return root.Field("robot").Expected(
        "a robot without joint_coupling or mimic joints (metrology datasets carry joint angles; "
        "coupled joints are read by robocal-dataset files, docs/kinematics.md \"Coupled joints\")");
  }
  StatusOr<MetrologyConfig> sensor = ParseMetrologyConfig(root.Field("sensor").Value().dump());
  if (!sensor.ok()) return sensor.status().WithPrefix(path + ": ");
  dataset.sensor = std::move(sensor).value();
  if (root.Has("start")) ROBOCAL_RETURN_IF_ERROR(ReadStart(root.Field("start"), &dataset.start));
  if (root.Has("calibration")) {
    const JsonNode calibration = root.Field("calibration");
    ROBOCAL_RETURN_IF_ERROR(calibration.ExpectObject({"fix", "free"}));
    if (calibration.Has("fix")) ROBOCAL_RETURN_IF_ERROR(calibration.Field("fix").ReadStringList(&dataset.fix));
    if (calibration.Has("free")) ROBOCAL_RETURN_IF_ERROR(calibration.Field("free").ReadStringList(&dataset.free));
  }
  ROBOCAL_RETURN_IF_ERROR(ReadStations(root.Field("stations"), &dataset));
  ROBOCAL_RETURN_IF_ERROR(ValidateCaptures(dataset, path));
  return dataset;
}

StatusOr<MetrologyDataset> LoadMetrologyDataset(const std::string& path) {
  const std::string absolute = std::filesystem::absolute(path).lexically_normal().string();
  StatusOr<std::string> text = ReadTextFile(absolute);
  if (!text.ok()) return text.status();
  return MetrologyDatasetFromJsonText(*text, absolute);
}

Status ValidateCaptures(const MetrologyDataset& dataset, const std::string& where) {
  const bool points = dataset.sensor.kind == MetrologyKind::kTrackerPoints;
  for (const MetrologyCapture& capture : dataset.captures) {
    const std::string at = where + ": " + capture.label + ": ";
    if (static_cast<int>(capture.joints.size()) != dataset.robot.NumJoints()) {
      return Status::Error(at + "expected " + std::to_string(dataset.robot.NumJoints()) +
                           " joint readings, got " + std::to_string(capture.joints.size()));
    }
    if (capture.station < 0 || capture.station >= dataset.NumStations()) {
      return Status::Error(at + "station " + std::to_string(capture.station) + " does not exist");
    }
    if (points != !capture.T_w_s.has_value() || (points && capture.p_w.empty())) {
      return Status::Error(at + "expected " +
                           (points ? std::string("reflector positions (tracker_points)")
                                   : std::string("a body pose (tracker_6dof)")));
    }
    for (int k : capture.reflectors) {
      if (k < 0 || k >= static_cast<int>(dataset.sensor.reflectors.size())) {
        return Status::Error(at + "reflector " + std::to_string(k) + " does not exist");
      }
    }
    if (points && dataset.sensor.HasRangeAngleModel()) {
      for (const Eigen::Vector3d& p : capture.p_w) {
        if (!(p.norm() > 0.0)) {
          return Status::Error(at + "a reflector at the tracker's origin (range 0) has no line of sight");
        }
      }
    }
  }
  return Status::Ok();
}

std::string MetrologyDatasetJson(const MetrologyDataset& dataset) {
  nlohmann::json document = {{"format", kMetrologyFormatName},
                             {"version", kMetrologyFormatVersion},
                             {"robot", internal::RobotToJson(dataset.robot)},
                             {"sensor", nlohmann::json::parse(MetrologyConfigToJson(dataset.sensor))}};
  if (!dataset.start.empty()) document["start"] = dataset.start;
  if (!dataset.fix.empty() || !dataset.free.empty()) {
    document["calibration"] = {{"fix", dataset.fix}, {"free", dataset.free}};
  }
  nlohmann::json stations = nlohmann::json::array();
  for (int l = 0; l < dataset.NumStations(); ++l) {
    nlohmann::json captures = nlohmann::json::array();
    for (const MetrologyCapture& capture : dataset.captures) {
      if (capture.station != l) continue;
      nlohmann::json item = {{"joints", capture.joints}};
      if (capture.time_s) item["time_s"] = *capture.time_s;
      if (capture.T_w_s) {
        const Eigen::Quaterniond q(capture.T_w_s->rotation);
        item["pose"] = {{"t_mm", Mm(capture.T_w_s->translation)},
                        {"q_wxyz", {q.w(), q.x(), q.y(), q.z()}}};
      } else {
        nlohmann::json reflectors = nlohmann::json::object();
        for (size_t i = 0; i < capture.p_w.size(); ++i) {
          reflectors[dataset.sensor.reflectors[static_cast<size_t>(capture.reflectors[i])].name] =
              Mm(capture.p_w[i]);
        }
        item["reflectors_mm"] = reflectors;
      }
      captures.push_back(item);
    }
    stations.push_back({{"name", dataset.station_names[static_cast<size_t>(l)]}, {"captures", captures}});
  }
  document["stations"] = stations;
  return document.dump(1) + "\n";
}

Status SaveMetrologyDataset(const MetrologyDataset& dataset, const std::string& path) {
  return WriteFileAtomically(path, MetrologyDatasetJson(dataset));
}

}  // namespace robocal::metrology
