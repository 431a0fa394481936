// Reading yaml-cpp nodes with errors that name the file, the field and what
// was expected (the error style of docs/dataset-format.md "Errors"):
//   "poses/3.yaml: qw: expected a number, got the string "one"".
// Private to the interop module.
#pragma once

#include <string>

#include <yaml-cpp/yaml.h>

#include "robocal/rigid3.h"
#include "robocal/status.h"

namespace robocal::interop_yaml {

// A node with the file it came from (as the user named it) and its path.
struct YamlField {
  YAML::Node node;
  std::string file;  // shown in messages
  std::string path;  // e.g. "data[2].pose"; empty at the top level

  YamlField() = default;
  YamlField(YAML::Node n, std::string f, std::string p)
      : node(std::move(n)), file(std::move(f)), path(std::move(p)) {}
  YamlField(const YamlField&) = default;
  // Rebinds: YAML::Node's own operator= would assign through into the node
  // it refers to (and so overwrite the document).
  YamlField& operator=(const YamlField& other) {
    node.reset(other.node);
    file = other.file;
    path = other.path;
    return *this;
  }

  bool Present() const { return node.IsDefined() && !node.IsNull(); }
  // The child `key` of a map (undefined when missing or when this is no map).
  YamlField Child(const std::string& key) const;
  YamlField Element(std::size_t index) const;
  // "FILE: PATH: expected WHAT, got DESCRIPTION" (PATH left out at the top).
  Status Expected(const std::string& what) const;
  // "FILE: PATH: MESSAGE".
  Status Error(const std::string& message) const;
};

// "the string "x"", "the number 2", "a map", "a list", "nothing (the field
// is missing)".
std::string DescribeNode(const YAML::Node& node);

// Parses a whole YAML file; `shown_name` prefixes errors.
StatusOr<YamlField> LoadYamlFile(const std::string& path, const std::string& shown_name);

// A finite number.
StatusOr<double> ReadNumber(const YamlField& field);
// An integer in [min_value, max_value].
StatusOr<int> ReadInteger(const YamlField& field, int min_value, int max_value);
// A non-empty string.
StatusOr<std::string> ReadString(const YamlField& field);
// A boolean (true/false, yes/no, on/off).
StatusOr<bool> ReadBool(const YamlField& field);

// industrial_calibration's pose map {x, y, z, qx, qy, qz, qw}: T_a_b with
// p_a = R(q) p_b + (x, y, z). The quaternion must have a norm within
// kQuaternionNormTolerance of 1 (it is then normalised).
constexpr double kQuaternionNormTolerance = 1e-3;
StatusOr<Rigid3d> ReadPose(const YamlField& field);

}  // namespace robocal::interop_yaml
