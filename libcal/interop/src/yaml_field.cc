// Reading yaml-cpp nodes with errors naming file and field (yaml_field.h).
#include "yaml_field.h"

#include <cmath>
#include <cstdio>
#include <limits>

#include <Eigen/Geometry>

namespace robocal::interop_yaml {

YamlField YamlField::Child(const std::string& key) const {
  const std::string child_path = path.empty() ? key : path + "." + key;
  if (!node.IsMap()) return YamlField(YAML::Node(YAML::NodeType::Undefined), file, child_path);
  const YAML::Node& map = node;
  const YAML::Node child = map[key];  // invalid ("zombie") when missing
  if (!child.IsDefined()) return YamlField(YAML::Node(YAML::NodeType::Undefined), file, child_path);
  return YamlField(child, file, child_path);
}

YamlField YamlField::Element(std::size_t index) const {
  const std::string element_path = path + "[" + std::to_string(index) + "]";
  if (!node.IsSequence() || index >= node.size()) {
    return YamlField(YAML::Node(YAML::NodeType::Undefined), file, element_path);
  }
  const YAML::Node& list = node;
  return YamlField(list[index], file, element_path);
}

Status YamlField::Error(const std::string& message) const {
  return Status::Error(file + ": " + (path.empty() ? "" : path + ": ") + message);
}

Status YamlField::Expected(const std::string& what) const {
  return Error("expected " + what + ", got " + DescribeNode(node));
}

std::string DescribeNode(const YAML::Node& node) {
  if (!node.IsDefined()) return "nothing (the field is missing)";
  if (node.IsNull()) return "nothing (the field is empty)";
  if (node.IsMap()) return "a map";
  if (node.IsSequence()) return "a list of " + std::to_string(node.size()) + " elements";
  const std::string text = node.Scalar();
  try {
    const double value = node.as<double>();
    if (std::isfinite(value)) return "the number " + text;
  } catch (const YAML::Exception&) {
  }
  return "the string \"" + text + "\"";
}

StatusOr<YamlField> LoadYamlFile(const std::string& path, const std::string& shown_name) {
  YamlField field(YAML::Node(), shown_name, "");
  try {
    field.node.reset(YAML::LoadFile(path));
  } catch (const YAML::BadFile&) {
    return Status::Error(shown_name + ": cannot open (" + path + ")");
  } catch (const YAML::ParserException& error) {
    return Status::Error(shown_name + ": not valid YAML: line " +
                         std::to_string(error.mark.line + 1) + ", column " +
                         std::to_string(error.mark.column + 1) + ": " + error.msg);
  } catch (const YAML::Exception& error) {
    return Status::Error(shown_name + ": not valid YAML: " + error.what());
  }
  return field;
}

StatusOr<double> ReadNumber(const YamlField& field) {
  if (!field.node.IsScalar()) return field.Expected("a number");
  double value = 0.0;
  try {
    value = field.node.as<double>();
  } catch (const YAML::Exception&) {
    return field.Expected("a number");
  }
  if (!std::isfinite(value)) return field.Expected("a finite number");
  return value;
}

StatusOr<int> ReadInteger(const YamlField& field, int min_value, int max_value) {
  const std::string range =
      "an integer in [" + std::to_string(min_value) + ", " + std::to_string(max_value) + "]";
  if (!field.node.IsScalar()) return field.Expected(range);
  long long value = 0;
  try {
    value = field.node.as<long long>();
  } catch (const YAML::Exception&) {
    return field.Expected(range);
  }
  if (value < min_value || value > max_value) return field.Expected(range);
  return static_cast<int>(value);
}

StatusOr<std::string> ReadString(const YamlField& field) {
  if (!field.node.IsScalar() || field.node.Scalar().empty()) {
    return field.Expected("a non-empty string");
  }
  return field.node.Scalar();
}

StatusOr<bool> ReadBool(const YamlField& field) {
  if (!field.node.IsScalar()) return field.Expected("true or false");
  try {
    return field.node.as<bool>();
  } catch (const YAML::Exception&) {
    return field.Expected("true or false");
  }
}

StatusOr<Rigid3d> ReadPose(const YamlField& field) {
  if (!field.node.IsMap()) {
    return field.Expected("a pose map with x, y, z [m] and qx, qy, qz, qw");
  }
  double values[7];
  const char* keys[7] = {"x", "y", "z", "qx", "qy", "qz", "qw"};
  for (int k = 0; k < 7; ++k) {
    StatusOr<double> value = ReadNumber(field.Child(keys[k]));
    if (!value.ok()) return value.status();
    values[k] = value.value();
  }
  const Eigen::Quaterniond q(values[6], values[3], values[4], values[5]);
  const double norm = q.norm();
  if (std::abs(norm - 1.0) > kQuaternionNormTolerance) {
    char text[64];
    std::snprintf(text, sizeof(text), "%.6g", norm);
    return field.Error("qx, qy, qz, qw: expected a unit quaternion (norm within " +
                       std::to_string(kQuaternionNormTolerance).substr(0, 5) +
                       " of 1), got norm " + text);
  }
  Rigid3d pose;
  pose.rotation = q.normalized().toRotationMatrix();
  pose.translation = Eigen::Vector3d(values[0], values[1], values[2]);
  return pose;
}

}  // namespace robocal::interop_yaml
