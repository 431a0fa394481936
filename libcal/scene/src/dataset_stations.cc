// The "stations" section of a dataset: placements of the calibration object,
// each a list of captures (docs/dataset-format.md "Stations and captures").
#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

#include "dataset_internal.h"
#include "robocal/joint_coupling.h"

namespace robocal::internal {
namespace {

constexpr double kDegree = M_PI / 180.0;
// Largest |time_s| accepted (docs/dataset-format.md).
constexpr double kMaxCaptureTime_s = 1e9;
constexpr double kMillimetre = 1e-3;

const std::vector<std::string> kCaptureKeys = {"joints_deg", "joints", "flange_pose", "time_s",
                                               "image",      "points", "cloud",       "weights"};

// How the robot pose of a capture is given; all captures must agree.
enum class PoseKind { kJoints, kFlangePose };

// The keys of `node` that are present among `keys`.
std::vector<std::string> PresentKeys(const JsonNode& node, const std::vector<std::string>& keys) {
  std::vector<std::string> present;
  for (const std::string& key : keys) {
    if (node.Has(key)) present.push_back(key);
  }
  return present;
}

std::string Listed(const std::vector<std::string>& keys) {
  if (keys.empty()) return "none";
  std::string text;
  for (size_t i = 0; i < keys.size(); ++i) {
    text += (i == 0 ? "" : (i + 1 == keys.size() ? " and " : ", ")) + keys[i];
  }
  return text;
}

// joints_deg: revolute joints in degrees, prismatic joints in millimetres;
// joints: SI (rad, m). Without coupling the readings are the joint angles and
// each must lie within its joint's limits.
Status ReadUncoupledJoints(const JsonNode& node, bool in_degrees, const RobotModel& robot,
                           std::vector<double>* joints) {
  const int n = robot.NumJoints();
  if (!node.IsArray() || static_cast<int>(node.Size()) != n) {
    return node.Expected("an array of " + std::to_string(n) + " numbers (robot " + robot.name +
                         " has " + std::to_string(n) + " joints)");
  }
  ROBOCAL_RETURN_IF_ERROR(node.ReadNumberArray(n, joints));
  for (int i = 0; i < n; ++i) {
    const bool revolute = robot.joints[i].type == JointType::kRevolute;
    // Display unit of this reading: the key's (joints_deg: deg or mm) or SI.
    const double unit = in_degrees ? (revolute ? kDegree : kMillimetre) : 1.0;
    const std::string unit_name = in_degrees ? (revolute ? " deg" : " mm") : (revolute ? " rad" : " m");
    if (in_degrees) (*joints)[i] *= unit;
    const auto [q_min, q_max] = JointLimits(robot.joints[i]);
    if ((*joints)[i] < q_min || (*joints)[i] > q_max) {
      std::ostringstream limits;
      limits << "a reading of joint " << i + 1 << " within its limits [" << q_min / unit << ", "
             << q_max / unit << "]" << unit_name << " (robot " << robot.name << ")";
      return node.Element(i).Expected(limits.str());
    }
  }
  return Status::Ok();
}

// Coupled joints (docs/kinematics.md "Coupled joints"): the m readings r
// (reading k in the unit of joint reading_joints[k]) become the model's joint
// angles q = C r + q0, each within its joint's limits.
Status ReadCoupledJoints(const JsonNode& node, bool in_degrees, const RobotModel& robot,
                         std::vector<double>* joints) {
  const int n = robot.NumJoints(), m = robot.NumReadings();
  if (!node.IsArray() || static_cast<int>(node.Size()) != m) {
    const std::string readings = std::to_string(m) + (m == 1 ? " number" : " numbers");
    return node.Expected("an array of " + readings + " (robot " + robot.name + " has " + std::to_string(m) +
                         (m == 1 ? " joint reading" : " joint readings") + " for its " + std::to_string(n) +
                         " coupled joints)");
  }
  std::vector<double> readings;
  ROBOCAL_RETURN_IF_ERROR(node.ReadNumberArray(m, &readings));
  for (int k = 0; k < m; ++k) {
    const bool revolute = robot.joints[robot.coupling.reading_joints[k]].type == JointType::kRevolute;
    if (in_degrees) readings[k] *= revolute ? kDegree : kMillimetre;
  }
  *joints = JointAnglesFromReadings(robot, readings);
  for (int i = 0; i < n; ++i) {
    const bool revolute = robot.joints[i].type == JointType::kRevolute;
    const double unit = in_degrees ? (revolute ? kDegree : kMillimetre) : 1.0;
    const std::string unit_name = in_degrees ? (revolute ? " deg" : " mm") : (revolute ? " rad" : " m");
    const auto [q_min, q_max] = JointLimits(robot.joints[i]);
    if ((*joints)[i] < q_min || (*joints)[i] > q_max) {
      std::ostringstream limits;
      limits << "readings whose joint angle q" << i + 1 << " = (C r + q0)_" << i + 1 << " = "
             << (*joints)[i] / unit << unit_name << " lies within its limits [" << q_min / unit << ", "
             << q_max / unit << "]" << unit_name << " (robot " << robot.name << ")";
      return node.Expected(limits.str());
    }
  }
  return Status::Ok();
}

// The joint angles of a capture from its readings (joints_deg or joints).
Status ReadJoints(const JsonNode& node, bool in_degrees, const RobotModel& robot,
                  std::vector<double>* joints) {
  if (robot.Coupled()) return ReadCoupledJoints(node, in_degrees, robot, joints);
  return ReadUncoupledJoints(node, in_degrees, robot, joints);
}

// flange_pose: T_b_t as {tx, ty, tz (m), alpha_deg, beta_deg, gamma_deg},
// R = Rx(alpha) Ry(beta) Rz(gamma) (paper eq. 1).
Status ReadFlangePose(const JsonNode& node, Rigid3d* T_b_t) {
  const std::vector<std::string> keys = {"tx", "ty", "tz", "alpha_deg", "beta_deg", "gamma_deg"};
  ROBOCAL_RETURN_IF_ERROR(node.ExpectObject(keys));
  Pose6d pose;
  for (int i = 0; i < 6; ++i) {
    ROBOCAL_RETURN_IF_ERROR(node.Field(keys[i]).ReadNumber(&pose[i]));
    if (i >= 3) pose[i] *= kDegree;
  }
  *T_b_t = RigidFromPose(pose);
  return Status::Ok();
}

// points: [[id, x_px, y_px], ...], ids unique within the capture.
Status ReadImagePoints(const JsonNode& node, std::vector<ImagePoint>* points) {
  ROBOCAL_RETURN_IF_ERROR(node.ExpectArray("points [id, x_px, y_px]"));
  std::map<int, size_t> first_index;
  points->resize(node.Size());
  for (size_t j = 0; j < node.Size(); ++j) {
    const JsonNode point = node.Element(j);
    if (!point.IsArray() || point.Size() != 3) return point.Expected("[id, x_px, y_px]");
    ImagePoint& p = (*points)[j];
    ROBOCAL_RETURN_IF_ERROR(point.Element(0).ReadInt(&p.id));
    ROBOCAL_RETURN_IF_ERROR(point.Element(1).ReadNumber(&p.p_i.x()));
    ROBOCAL_RETURN_IF_ERROR(point.Element(2).ReadNumber(&p.p_i.y()));
    const auto [it, inserted] = first_index.emplace(p.id, j);
    if (!inserted) {
      return point.Element(0).Expected("an id not used before in this capture (also at " +
                                       node.Path() + "[" + std::to_string(it->second) + "])");
    }
  }
  return Status::Ok();
}

std::string LowerExtension(const std::string& path) {
  std::string extension = std::filesystem::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension;
}

Status ReadObservation(const JsonNode& node, const std::string& base_dir, Capture* capture) {
  const std::vector<std::string> sources = PresentKeys(node, {"image", "points", "cloud"});
  if (sources.size() != 1) {
    return node.Error("expected exactly one observation source (image, points or cloud), got " +
                      Listed(sources));
  }
  if (sources[0] == "image") {
    capture->source = ObservationSource::kImage;
    ROBOCAL_RETURN_IF_ERROR(ReadExistingFile(node.Field("image"), base_dir, &capture->image_file));
  } else if (sources[0] == "cloud") {
    capture->source = ObservationSource::kCloud;
    const JsonNode cloud = node.Field("cloud");
    ROBOCAL_RETURN_IF_ERROR(ReadExistingFile(cloud, base_dir, &capture->cloud_file));
    const std::string extension = LowerExtension(capture->cloud_file);
    if (extension != ".ply" && extension != ".pcd") {
      return cloud.Expected("a point-cloud file ending in .ply or .pcd");
    }
  } else {
    capture->source = ObservationSource::kPoints;
    ROBOCAL_RETURN_IF_ERROR(ReadImagePoints(node.Field("points"), &capture->points));
  }

  const JsonNode weights = node.Field("weights");
  if (weights.Exists()) {
    if (capture->source != ObservationSource::kPoints) {
      return weights.Error("expected weights only together with \"points\", got them with \"" +
                           sources[0] + "\"");
    }
    const int n = static_cast<int>(capture->points.size());
    if (!weights.IsArray() || static_cast<int>(weights.Size()) != n) {
      return weights.Expected("an array of " + std::to_string(n) +
                              " positive numbers (one per point)");
    }
    capture->point_weights.resize(n);
    for (int j = 0; j < n; ++j) {
      ROBOCAL_RETURN_IF_ERROR(weights.Element(j).ReadPositiveNumber(&capture->point_weights[j]));
    }
  }
  return Status::Ok();
}

// Everything the stations share: the first capture fixes how robot poses
// and observations are given; every later capture must agree.
struct Agreement {
  std::optional<PoseKind> pose_kind;
  std::optional<bool> pixels;  // image/points (true) or cloud (false)
  std::string first_path;      // JSON path of the capture that fixed them
};

Status ReadCapture(const JsonNode& node, const std::string& base_dir, const RobotModel& robot,
                   bool has_robot, Agreement* agreement, Capture* capture) {
  ROBOCAL_RETURN_IF_ERROR(node.ExpectObject(kCaptureKeys));
  const std::vector<std::string> poses = PresentKeys(node, {"joints_deg", "joints", "flange_pose"});
  if (poses.size() != 1) {
    return node.Error("expected exactly one robot pose (joints_deg, joints or flange_pose), got " +
                      Listed(poses));
  }
  const PoseKind kind = poses[0] == "flange_pose" ? PoseKind::kFlangePose : PoseKind::kJoints;
  if (agreement->pose_kind && *agreement->pose_kind != kind) {
    return node.Field(poses[0]).Error(
        std::string("expected ") +
        (*agreement->pose_kind == PoseKind::kJoints ? "joint readings (joints_deg or joints)"
                                                    : "a flange_pose") +
        " like " + agreement->first_path + " (all captures of a dataset must agree), got " +
        poses[0]);
  }
  if (kind == PoseKind::kFlangePose) {
    Rigid3d T_b_t;
    ROBOCAL_RETURN_IF_ERROR(ReadFlangePose(node.Field("flange_pose"), &T_b_t));
    capture->T_b_t = T_b_t;
  } else {
    if (!has_robot) {
      return node.Field(poses[0]).Error(
          "expected a flange_pose, because the dataset has no \"robot\" section, got " + poses[0]);
    }
    std::vector<double> joints;
    ROBOCAL_RETURN_IF_ERROR(
        ReadJoints(node.Field(poses[0]), poses[0] == "joints_deg", robot, &joints));
    capture->joints = joints;
  }

  const JsonNode time = node.Field("time_s");
  if (time.Exists()) {
    double seconds = 0.0;
    ROBOCAL_RETURN_IF_ERROR(time.ReadNumber(&seconds));
    // The clock of the time-dependent effects (t - min t, squared and
    // multiplied there): a bound where it enters, not an overflow later.
    if (!(std::abs(seconds) <= kMaxCaptureTime_s)) {
      return time.Expected("a time stamp within +-1e9 s (about 32 years)");
    }
    capture->time_s = seconds;
  }

  ROBOCAL_RETURN_IF_ERROR(ReadObservation(node, base_dir, capture));
  const bool pixels = capture->source != ObservationSource::kCloud;
  if (agreement->pixels && *agreement->pixels != pixels) {
    return node.Error(std::string("expected ") +
                      (*agreement->pixels ? "an image or points" : "a cloud") + " like " +
                      agreement->first_path +
                      " (one sensor: all captures are images/points or all are clouds), got " +
                      (pixels ? "image observations" : "a cloud"));
  }
  if (!agreement->pose_kind) {
    agreement->pose_kind = kind;
    agreement->pixels = pixels;
    agreement->first_path = node.Path();
  }
  return Status::Ok();
}

}  // namespace

Status ReadStationsSection(const JsonNode& node, const std::string& base_dir,
                           const RobotModel& robot, bool has_robot,
                           std::vector<Station>* stations) {
  if (!node.IsArray() || node.Size() == 0) {
    return node.Expected("a non-empty array of stations {\"captures\": [...]}");
  }
  Agreement agreement;
  stations->resize(node.Size());
  for (size_t l = 0; l < node.Size(); ++l) {
    const JsonNode station = node.Element(l);
    ROBOCAL_RETURN_IF_ERROR(station.ExpectObject({"name", "captures"}));
    const JsonNode name = station.Field("name");
    if (name.Exists()) ROBOCAL_RETURN_IF_ERROR(name.ReadString(&(*stations)[l].name));
    const JsonNode captures = station.Field("captures");
    if (!captures.IsArray() || captures.Size() == 0) {
      return captures.Expected("a non-empty array of captures");
    }
    (*stations)[l].captures.resize(captures.Size());
    for (size_t k = 0; k < captures.Size(); ++k) {
      ROBOCAL_RETURN_IF_ERROR(ReadCapture(captures.Element(k), base_dir, robot, has_robot,
                                          &agreement, &(*stations)[l].captures[k]));
    }
  }
  return Status::Ok();
}

}  // namespace robocal::internal
