#include "robocal/robot_io.h"

#include <cmath>

#include "robocal/file_io.h"
#include "robocal/joint_coupling.h"
#include "json_node.h"
#include "robocal/share_files.h"
#include "robot_io_json.h"
#include "robocal/urdf_robot.h"

namespace robocal {
namespace {

constexpr double kDegree = M_PI / 180.0;

using internal::JsonNode;

// An angle given either as "<key>_deg" (degrees) or "<key>" (rad); exactly
// one of them unless `optional` (then absent = 0).
Status ReadAngle(const JsonNode& joint, const std::string& key, bool optional, double* out) {
  const JsonNode deg = joint.Field(key + "_deg");
  const JsonNode rad = joint.Field(key);
  if (deg.Exists() && rad.Exists()) {
    return rad.Error("expected either " + key + "_deg or " + key + " (rad), not both");
  }
  if (rad.Exists()) return rad.ReadNumber(out);
  if (!deg.Exists() && optional) {
    *out = 0.0;
    return Status::Ok();
  }
  double degrees = 0.0;
  if (!deg.Exists()) return deg.Expected("a number (degrees; or \"" + key + "\" in rad)");
  ROBOCAL_RETURN_IF_ERROR(deg.ReadNumber(&degrees));
  *out = degrees * kDegree;
  return Status::Ok();
}

// Optional joint limits [min, max] of the reading: "limits_deg" (revolute
// joints, degrees) or "limits" (SI: rad or m); min < max.
Status ReadLimits(const JsonNode& joint_node, NominalJoint* joint) {
  const JsonNode deg = joint_node.Field("limits_deg");
  const JsonNode si = joint_node.Field("limits");
  if (deg.Exists() && si.Exists()) {
    return si.Error("expected either limits_deg or limits (SI), not both");
  }
  if (!deg.Exists() && !si.Exists()) return Status::Ok();
  const JsonNode node = deg.Exists() ? deg : si;
  if (deg.Exists() && joint->type != JointType::kRevolute) {
    return deg.Error("expected limits_deg only on a revolute joint (use \"limits\" in m)");
  }
  std::vector<double> limits;
  if (!node.IsArray() || node.Size() != 2) return node.Expected("[min, max]");
  ROBOCAL_RETURN_IF_ERROR(node.ReadNumberArray(2, &limits));
  if (!(limits[0] < limits[1])) return node.Expected("[min, max] with min < max");
  const double scale = deg.Exists() ? kDegree : 1.0;
  joint->has_limits = true;
  joint->q_min = limits[0] * scale;
  joint->q_max = limits[1] * scale;
  return Status::Ok();
}

Status ReadJoint(const JsonNode& node, NominalJoint* joint) {
  if (!node.IsObject()) {
    return node.Expected(
        "a joint object {\"type\", \"theta_deg\", \"d\", \"a\", \"alpha_deg\", \"beta_deg\"}");
  }
  ROBOCAL_RETURN_IF_ERROR(node.ExpectObject(
      {"type", "theta_deg", "theta", "d", "a", "alpha_deg", "alpha", "beta_deg", "beta",
       "limits_deg", "limits"}));
  const JsonNode type = node.Field("type");
  const std::string expected_type = "\"revolute\" or \"prismatic\"";
  if (!type.IsString()) return type.Expected(expected_type);
  const std::string type_name = type.Value().get<std::string>();
  if (type_name == "revolute") {
    joint->type = JointType::kRevolute;
  } else if (type_name == "prismatic") {
    joint->type = JointType::kPrismatic;
  } else {
    return type.Expected(expected_type);
  }
  ROBOCAL_RETURN_IF_ERROR(ReadAngle(node, "theta", false, &joint->theta));
  ROBOCAL_RETURN_IF_ERROR(node.Field("d").ReadNumber(&joint->d));
  ROBOCAL_RETURN_IF_ERROR(node.Field("a").ReadNumber(&joint->a));
  ROBOCAL_RETURN_IF_ERROR(ReadAngle(node, "alpha", false, &joint->alpha));
  ROBOCAL_RETURN_IF_ERROR(ReadAngle(node, "beta", true, &joint->beta));
  return ReadLimits(node, joint);
}

// Unit of joint j's values in "<x>_deg" fields: deg (revolute) or mm (prismatic).
double DisplayUnit(const NominalJoint& joint) {
  return joint.type == JointType::kRevolute ? kDegree : 1e-3;
}

// "joint_coupling": {"matrix": [[C_11, ..., C_1m], ... n rows],
//                    "reading_joints": [1-based joint of each reading],   (optional for m = n)
//                    "offset_deg": [q0 in deg / mm] or "offset": [q0 in rad / m]}   (optional, 0)
// for q = C r + q0 (docs/kinematics.md "Coupled joints").
Status ReadJointCoupling(const JsonNode& node, RobotModel* robot) {
  const int n = robot->NumJoints();
  const std::string expected = "a coupling object {\"matrix\", \"reading_joints\", \"offset_deg\"}";
  if (!node.IsObject()) return node.Expected(expected);
  ROBOCAL_RETURN_IF_ERROR(node.ExpectObject({"matrix", "reading_joints", "offset_deg", "offset"}));
  JointCoupling coupling;
  const JsonNode matrix = node.Field("matrix");
  const std::string expected_matrix = "an array of " + std::to_string(n) +
                                      " rows (one per joint) of 1 to " + std::to_string(n) +
                                      " numbers each (one per reading)";
  if (!matrix.IsArray() || static_cast<int>(matrix.Size()) != n) return matrix.Expected(expected_matrix);
  const JsonNode first = matrix.Element(0);
  if (!first.IsArray() || first.Size() == 0 || static_cast<int>(first.Size()) > n) {
    return first.Expected(expected_matrix);
  }
  const int m = static_cast<int>(first.Size());
  for (int j = 0; j < n; ++j) {
    const JsonNode row = matrix.Element(static_cast<size_t>(j));
    if (!row.IsArray() || static_cast<int>(row.Size()) != m) {
      return row.Expected("a row of " + std::to_string(m) + " numbers (one per reading, as row 1)");
    }
    std::vector<double> values;
    ROBOCAL_RETURN_IF_ERROR(row.ReadNumberArray(m, &values));
    coupling.matrix.insert(coupling.matrix.end(), values.begin(), values.end());
  }
  const JsonNode reading_joints = node.Field("reading_joints");
  if (reading_joints.Exists()) {
    std::vector<int> joints;
    const std::string what = "an array of " + std::to_string(m) +
                             " strictly increasing joint numbers 1 to " + std::to_string(n) +
                             " (the joint whose type and unit each reading has)";
    ROBOCAL_RETURN_IF_ERROR(reading_joints.ReadIntArray(m, 1, n, what, &joints));
    for (int k = 0; k < m; ++k) {
      if (k > 0 && joints[static_cast<size_t>(k)] <= joints[static_cast<size_t>(k - 1)]) {
        return reading_joints.Error("expected " + what + ", got joint " + std::to_string(joints[static_cast<size_t>(k)]) +
                                    " after joint " + std::to_string(joints[static_cast<size_t>(k - 1)]));
      }
      coupling.reading_joints.push_back(joints[static_cast<size_t>(k)] - 1);
    }
  } else if (m == n) {
    for (int k = 0; k < m; ++k) coupling.reading_joints.push_back(k);
  } else {
    return reading_joints.Expected("the joint (1 to " + std::to_string(n) + ") of each of the " +
                                   std::to_string(m) + " readings, as the matrix has fewer columns than rows");
  }
  const JsonNode offset_deg = node.Field("offset_deg");
  const JsonNode offset = node.Field("offset");
  if (offset_deg.Exists() && offset.Exists()) {
    return offset.Error("expected either offset_deg or offset (SI), not both");
  }
  coupling.offset.assign(static_cast<size_t>(n), 0.0);
  if (offset_deg.Exists() || offset.Exists()) {
    const JsonNode given = offset_deg.Exists() ? offset_deg : offset;
    if (!given.IsArray() || static_cast<int>(given.Size()) != n) {
      return given.Expected("an array of " + std::to_string(n) + " numbers (one per joint)");
    }
    ROBOCAL_RETURN_IF_ERROR(given.ReadNumberArray(n, &coupling.offset));
    if (offset_deg.Exists()) {
      for (int j = 0; j < n; ++j) coupling.offset[static_cast<size_t>(j)] *= DisplayUnit(robot->joints[static_cast<size_t>(j)]);
    }
  }
  robot->coupling = std::move(coupling);
  const std::string problem = JointCouplingProblem(*robot);
  if (!problem.empty()) return matrix.Error(problem);
  return Status::Ok();
}

}  // namespace

StatusOr<RobotModel> RobotModelFromJson(const nlohmann::json& value,
                                        const std::string& file_for_messages,
                                        const std::string& json_path) {
  const JsonNode root = JsonNode::At(value, json_path, file_for_messages);
  if (!root.IsObject()) return root.Expected("a robot object {\"name\", \"joints\"}");
  ROBOCAL_RETURN_IF_ERROR(root.ExpectObject({"name", "description", "joints", "joint_coupling"}));
  RobotModel robot;
  ROBOCAL_RETURN_IF_ERROR(root.Field("name").ReadString(&robot.name));
  const JsonNode description = root.Field("description");
  if (description.Exists() && !description.IsString()) return description.Expected("a string");
  const JsonNode joints = root.Field("joints");
  const std::string expected_joints =
      "an array of 1 to " + std::to_string(kMaxJoints) + " joint objects";
  if (!joints.IsArray() || joints.Size() == 0 || joints.Size() > static_cast<size_t>(kMaxJoints)) {
    return joints.Expected(expected_joints);
  }
  for (size_t i = 0; i < joints.Size(); ++i) {
    NominalJoint nominal;
    ROBOCAL_RETURN_IF_ERROR(ReadJoint(joints.Element(i), &nominal));
    robot.joints.push_back(nominal);
  }
  const JsonNode coupling = root.Field("joint_coupling");
  if (coupling.Exists()) ROBOCAL_RETURN_IF_ERROR(ReadJointCoupling(coupling, &robot));
  return robot;
}

StatusOr<RobotModel> RobotModelFromJsonText(const std::string& text,
                                            const std::string& file_for_messages) {
  // Every json::exception (a number beyond double, 1e400, is out_of_range,
  // not parse_error) becomes the one-line "<file>: not valid JSON: ...".
  const StatusOr<nlohmann::json> value = internal::ParseJson(text, file_for_messages);
  if (!value.ok()) return value.status();
  return RobotModelFromJson(*value, file_for_messages, "");
}

StatusOr<RobotModel> LoadRobotModel(const std::string& path) {
  if (IsUrdfPath(path)) return LoadUrdfRobot(path);
  const StatusOr<std::string> text = ReadTextFile(path);
  if (!text.ok()) return text.status();
  return RobotModelFromJsonText(*text, path);
}

StatusOr<RobotModel> LoadRobotModelByName(const std::string& name) {
  const bool plain = !name.empty() && name.find_first_not_of(
                                          "abcdefghijklmnopqrstuvwxyz"
                                          "ABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-") ==
                                          std::string::npos;
  if (!plain) {
    return Status::Error("robot model name \"" + name +
                         "\": expected a name of share/robots/ such as \"ur5e\" "
                         "(letters, digits, _ and - only)");
  }
  // The robot file format first, then URDF (share/robots/panda.urdf for "panda").
  const StatusOr<std::string> path = FindShareFile("robots/" + name + ".json");
  if (path.ok()) return LoadRobotModel(*path);
  const StatusOr<std::string> urdf = FindShareFile("robots/" + name + ".urdf");
  if (urdf.ok()) return LoadUrdfRobot(*urdf);
  return Status::Error("robot model \"" + name + "\": no file robots/" + name + ".json or robots/" +
                       name + ".urdf in the share folders: " + path.message());
}

namespace {

// The file format; Json = nlohmann::ordered_json keeps the documented key order.
template <typename Json>
Json RobotJson(const RobotModel& robot) {
  Json joints = Json::array();
  for (const NominalJoint& joint : robot.joints) {
    Json j = Json::object();
    j["type"] = joint.type == JointType::kRevolute ? "revolute" : "prismatic";
    j["theta_deg"] = joint.theta / kDegree;
    j["d"] = joint.d;
    j["a"] = joint.a;
    j["alpha_deg"] = joint.alpha / kDegree;
    j["beta_deg"] = joint.beta / kDegree;
    if (joint.has_limits && joint.type == JointType::kRevolute) {
      j["limits_deg"] = {joint.q_min / kDegree, joint.q_max / kDegree};
    } else if (joint.has_limits) {
      j["limits"] = {joint.q_min, joint.q_max};
    }
    joints.push_back(j);
  }
  Json value = Json::object();
  value["name"] = robot.name;
  value["joints"] = joints;
  if (robot.Coupled()) {
    const int n = robot.NumJoints(), m = robot.NumReadings();
    Json matrix = Json::array();
    for (int j = 0; j < n; ++j) {
      Json row = Json::array();
      for (int k = 0; k < m; ++k) row.push_back(robot.coupling.Factor(j, k));
      matrix.push_back(row);
    }
    Json reading_joints = Json::array();
    for (int joint : robot.coupling.reading_joints) reading_joints.push_back(joint + 1);
    Json coupling = Json::object();
    coupling["matrix"] = matrix;
    coupling["reading_joints"] = reading_joints;
    coupling["offset"] = robot.coupling.offset;  // SI: bit-exact
    value["joint_coupling"] = coupling;
  }
  return value;
}

}  // namespace

nlohmann::json RobotModelToJsonValue(const RobotModel& robot) {
  return RobotJson<nlohmann::json>(robot);
}

std::string RobotModelToJson(const RobotModel& robot) {
  return RobotJson<nlohmann::ordered_json>(robot).dump(2) + "\n";
}

}  // namespace robocal
