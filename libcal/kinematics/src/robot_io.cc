#include "robocal/robot_io.h"

#include <cmath>
#include <set>
#include <sstream>

#include "robocal/file_io.h"
#include "robocal/share_files.h"
#include "robot_io_json.h"

namespace robocal {
namespace {

constexpr double kDegree = M_PI / 180.0;

std::string JoinPath(const std::string& parent, const std::string& child) {
  if (parent.empty()) return child;
  if (!child.empty() && child[0] == '[') return parent + child;
  return parent + "." + child;
}

std::string Describe(const nlohmann::json* value) {
  if (value == nullptr) return "nothing (the field is missing)";
  if (value->is_null()) return "null";
  if (value->is_boolean()) return value->get<bool>() ? "true" : "false";
  if (value->is_number()) {
    std::ostringstream out;
    out << "the number " << value->get<double>();
    return out.str();
  }
  if (value->is_string()) return "the string " + value->dump();
  if (value->is_array()) return "an array of " + std::to_string(value->size()) + " elements";
  return "an object";
}

// Validation context: the file and JSON path of one value.
struct Node {
  const nlohmann::json* value;
  std::string path;
  const std::string* file;

  Status Expected(const std::string& what) const {
    return Status::Error(*file + ": " + (path.empty() ? "top level" : path) + ": expected " +
                         what + ", got " + Describe(value));
  }
  Node Field(const std::string& key) const {
    const nlohmann::json* child = nullptr;
    if (value != nullptr && value->is_object()) {
      const auto it = value->find(key);
      if (it != value->end()) child = &*it;
    }
    return Node{child, JoinPath(path, key), file};
  }
  Status ExpectObjectWithKeys(const std::set<std::string>& allowed, const std::string& what) const {
    if (value == nullptr || !value->is_object()) return Expected(what);
    for (auto it = value->begin(); it != value->end(); ++it) {
      if (allowed.count(it.key()) == 0) {
        std::string names;
        for (const std::string& name : allowed) names += (names.empty() ? "" : ", ") + name;
        return Status::Error(*file + ": " + JoinPath(path, it.key()) +
                             ": unknown key, expected one of " + names);
      }
    }
    return Status::Ok();
  }
  Status ReadNumber(double* out) const {
    if (value == nullptr || !value->is_number()) return Expected("a number");
    *out = value->get<double>();
    if (!std::isfinite(*out)) return Expected("a finite number");
    return Status::Ok();
  }
};

// An angle given either as "<key>_deg" (degrees) or "<key>" (rad); exactly
// one of them unless `optional` (then absent = 0).
Status ReadAngle(const Node& joint, const std::string& key, bool optional, double* out) {
  const Node deg = joint.Field(key + "_deg");
  const Node rad = joint.Field(key);
  if (deg.value != nullptr && rad.value != nullptr) {
    return Status::Error(*joint.file + ": " + rad.path + ": expected either " + key + "_deg or " +
                         key + " (rad), not both");
  }
  if (rad.value != nullptr) return rad.ReadNumber(out);
  if (deg.value == nullptr && optional) {
    *out = 0.0;
    return Status::Ok();
  }
  double degrees = 0.0;
  if (deg.value == nullptr) return deg.Expected("a number (degrees; or \"" + key + "\" in rad)");
  ROBOCAL_RETURN_IF_ERROR(deg.ReadNumber(&degrees));
  *out = degrees * kDegree;
  return Status::Ok();
}

Status ReadJoint(const Node& node, NominalJoint* joint) {
  ROBOCAL_RETURN_IF_ERROR(node.ExpectObjectWithKeys(
      {"type", "theta_deg", "theta", "d", "a", "alpha_deg", "alpha", "beta_deg", "beta"},
      "a joint object {\"type\", \"theta_deg\", \"d\", \"a\", \"alpha_deg\", \"beta_deg\"}"));
  const Node type = node.Field("type");
  const std::string expected_type = "\"revolute\" or \"prismatic\"";
  if (type.value == nullptr || !type.value->is_string()) return type.Expected(expected_type);
  const std::string type_name = type.value->get<std::string>();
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
  return Status::Ok();
}

}  // namespace

StatusOr<RobotModel> RobotModelFromJson(const nlohmann::json& value,
                                        const std::string& file_for_messages,
                                        const std::string& json_path) {
  const Node root{&value, json_path, &file_for_messages};
  ROBOCAL_RETURN_IF_ERROR(root.ExpectObjectWithKeys(
      {"name", "description", "joints"}, "a robot object {\"name\", \"joints\"}"));
  RobotModel robot;
  const Node name = root.Field("name");
  if (name.value == nullptr || !name.value->is_string() || name.value->get<std::string>().empty()) {
    return name.Expected("a non-empty string");
  }
  robot.name = name.value->get<std::string>();
  const Node description = root.Field("description");
  if (description.value != nullptr && !description.value->is_string()) {
    return description.Expected("a string");
  }
  const Node joints = root.Field("joints");
  const std::string expected_joints =
      "an array of 1 to " + std::to_string(kMaxJoints) + " joint objects";
  if (joints.value == nullptr || !joints.value->is_array() || joints.value->empty() ||
      joints.value->size() > static_cast<size_t>(kMaxJoints)) {
    return joints.Expected(expected_joints);
  }
  for (size_t i = 0; i < joints.value->size(); ++i) {
    const Node joint{&(*joints.value)[i], joints.path + "[" + std::to_string(i) + "]",
                     &file_for_messages};
    NominalJoint nominal;
    ROBOCAL_RETURN_IF_ERROR(ReadJoint(joint, &nominal));
    robot.joints.push_back(nominal);
  }
  return robot;
}

StatusOr<RobotModel> RobotModelFromJsonText(const std::string& text,
                                            const std::string& file_for_messages) {
  nlohmann::json value;
  try {
    value = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& error) {
    std::string what = error.what();
    for (char& c : what) {
      if (c == '\n') c = ' ';
    }
    return Status::Error(file_for_messages + ": not valid JSON: " + what);
  }
  return RobotModelFromJson(value, file_for_messages, "");
}

StatusOr<RobotModel> LoadRobotModel(const std::string& path) {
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
  const StatusOr<std::string> path = FindShareFile("robots/" + name + ".json");
  if (!path.ok()) {
    return Status::Error("robot model \"" + name + "\": no file robots/" + name +
                         ".json in the share folders: " + path.message());
  }
  return LoadRobotModel(*path);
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
    joints.push_back(j);
  }
  Json value = Json::object();
  value["name"] = robot.name;
  value["joints"] = joints;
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
