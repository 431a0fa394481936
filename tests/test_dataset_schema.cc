// docs/dataset.schema.json and the loader cannot drift apart silently: the
// schema lists exactly the top-level keys LoadDataset accepts and requires,
// every example dataset is valid under it, and the structurally bad datasets
// LoadDataset rejects are rejected by it too. The check uses a small
// validator for the subset of JSON Schema 2020-12 the schema uses (below).
#include <cmath>
#include <functional>
#include <regex>
#include <set>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "dataset_test_util.h"
#include "robocal/dataset.h"

namespace robocal {
namespace {

using dataset_test::ReadJsonFile;
using dataset_test::TestDataFile;
using nlohmann::json;

const json& Schema() {
  static const json schema = ReadJsonFile(TestDataFile("../../docs/dataset.schema.json"));
  return schema;
}

// A validator for the keywords docs/dataset.schema.json uses. An unknown
// keyword fails the test, so the schema cannot outgrow the validator.
class SchemaSubsetValidator {
 public:
  explicit SchemaSubsetValidator(const json& root) : root_(root) {}

  // Returns "" when `value` is valid, else the path of the first violation.
  std::string Check(const json& value, const json& schema, const std::string& path) const {
    for (const auto& [keyword, argument] : schema.items()) {
      if (!kKnown.count(keyword)) {
        ADD_FAILURE() << "schema keyword \"" << keyword << "\" not supported by the test";
      }
    }
    if (schema.contains("$ref")) {
      const std::string ref = schema["$ref"];
      EXPECT_EQ(ref.rfind("#/$defs/", 0), 0u) << ref;
      const std::string error = Check(value, root_.at("$defs").at(ref.substr(8)), path);
      if (!error.empty()) return error;
    }
    if (schema.contains("type") && !HasType(value, schema["type"])) return path + ": type";
    if (schema.contains("const") && value != schema["const"]) return path + ": const";
    if (value.is_string()) {
      const std::string text = value;
      if (schema.contains("minLength") && text.size() < schema["minLength"].get<size_t>()) {
        return path + ": minLength";
      }
      if (schema.contains("pattern") &&
          !std::regex_search(text, std::regex(schema["pattern"].get<std::string>()))) {
        return path + ": pattern";
      }
    }
    if (value.is_number()) {
      const double x = value;
      if (schema.contains("minimum") && x < schema["minimum"].get<double>()) return path + ": minimum";
      if (schema.contains("exclusiveMinimum") && x <= schema["exclusiveMinimum"].get<double>()) {
        return path + ": exclusiveMinimum";
      }
    }
    if (value.is_array()) {
      if (schema.contains("minItems") && value.size() < schema["minItems"].get<size_t>()) {
        return path + ": minItems";
      }
      if (schema.contains("maxItems") && value.size() > schema["maxItems"].get<size_t>()) {
        return path + ": maxItems";
      }
      const size_t prefix = schema.contains("prefixItems") ? schema["prefixItems"].size() : 0;
      for (size_t i = 0; i < value.size(); ++i) {
        const std::string at = path + "[" + std::to_string(i) + "]";
        std::string error;
        if (i < prefix) error = Check(value[i], schema["prefixItems"][i], at);
        else if (schema.contains("items")) error = Check(value[i], schema["items"], at);
        if (!error.empty()) return error;
      }
    }
    if (value.is_object()) {
      for (const json& key : schema.value("required", json::array())) {
        if (!value.contains(key.get<std::string>())) return path + "." + key.get<std::string>() + ": required";
      }
      const json dependent = schema.value("dependentRequired", json::object());
      for (const auto& [key, needed] : dependent.items()) {
        if (!value.contains(key)) continue;
        for (const json& other : needed) {
          if (!value.contains(other.get<std::string>())) return path + "." + key + ": dependentRequired";
        }
      }
      const json properties = schema.value("properties", json::object());
      for (const auto& [key, member] : value.items()) {
        const std::string at = path.empty() ? key : path + "." + key;
        std::string error;
        if (properties.contains(key)) {
          error = Check(member, properties[key], at);
        } else if (schema.contains("additionalProperties")) {
          const json& extra = schema["additionalProperties"];
          if (extra.is_boolean()) error = extra.get<bool>() ? "" : at + ": additionalProperties";
          else error = Check(member, extra, at);
        }
        if (!error.empty()) return error;
      }
    }
    for (const json& sub : schema.value("allOf", json::array())) {
      const std::string error = Check(value, sub, path);
      if (!error.empty()) return error;
    }
    if (schema.contains("anyOf") && Matching(value, schema["anyOf"], path) == 0) return path + ": anyOf";
    if (schema.contains("oneOf") && Matching(value, schema["oneOf"], path) != 1) return path + ": oneOf";
    return "";
  }

 private:
  int Matching(const json& value, const json& alternatives, const std::string& path) const {
    int count = 0;
    for (const json& sub : alternatives) count += Check(value, sub, path).empty() ? 1 : 0;
    return count;
  }

  static bool HasType(const json& value, const std::string& type) {
    if (type == "object") return value.is_object();
    if (type == "array") return value.is_array();
    if (type == "string") return value.is_string();
    if (type == "number") return value.is_number();
    if (type == "boolean") return value.is_boolean();
    if (type == "integer") {
      return value.is_number_integer() ||
             (value.is_number_float() && value.get<double>() == std::floor(value.get<double>()));
    }
    ADD_FAILURE() << "type \"" << type << "\" not supported by the test";
    return false;
  }

  const std::set<std::string> kKnown = {
      "$schema", "$id", "$defs", "$ref", "title", "description", "type", "const", "minLength",
      "pattern", "minimum", "exclusiveMinimum", "minItems", "maxItems", "items", "prefixItems",
      "required", "dependentRequired", "properties", "additionalProperties", "allOf", "anyOf",
      "oneOf"};
  const json& root_;
};

std::set<std::string> AsSet(const std::vector<std::string>& names) {
  return std::set<std::string>(names.begin(), names.end());
}

TEST(DatasetSchema, IsDraft2020_12AndListsExactlyTheLoadersTopLevelKeys) {
  const json& schema = Schema();
  ASSERT_TRUE(schema.is_object()) << "docs/dataset.schema.json does not parse";
  EXPECT_EQ(schema.at("$schema"), "https://json-schema.org/draft/2020-12/schema");
  EXPECT_EQ(schema.at("additionalProperties"), false);
  std::set<std::string> listed;
  for (const auto& item : schema.at("properties").items()) listed.insert(item.key());
  EXPECT_EQ(listed, AsSet(DatasetTopLevelKeys()));
  EXPECT_EQ(AsSet(schema.at("required").get<std::vector<std::string>>()),
            AsSet(DatasetRequiredTopLevelKeys()));
  EXPECT_EQ(schema.at("properties").at("format").at("const"), kDatasetFormatName);
  EXPECT_EQ(schema.at("properties").at("version").at("const"), kDatasetFormatVersion);
}

TEST(DatasetSchema, ExampleDatasetsAreValidUnderTheSchema) {
  const SchemaSubsetValidator validator(Schema());
  for (const char* name : {"minimal_points_dataset.json", "hand_eye_only_dataset.json",
                           "cloud_dataset.json"}) {
    const json document = ReadJsonFile(TestDataFile(name));
    EXPECT_EQ(validator.Check(document, Schema(), ""), "") << name;
    EXPECT_TRUE(LoadDataset(TestDataFile(name)).ok()) << name;
  }
}

// Structural faults: the loader and the schema must both reject each one.
TEST(DatasetSchema, RejectsWhatTheLoaderRejects) {
  const SchemaSubsetValidator validator(Schema());
  const json minimal = ReadJsonFile(TestDataFile("minimal_points_dataset.json"));
  struct Case {
    std::string name;
    std::function<void(json&)> spoil;
  };
  const std::vector<Case> cases = {
      {"unknown top-level key", [](json& d) { d["extra"] = 1; }},
      {"missing sensor", [](json& d) { d.erase("sensor"); }},
      {"missing sensor.plugin", [](json& d) { d["sensor"].erase("plugin"); }},
      {"version 2", [](json& d) { d["version"] = 2; }},
      {"string joints", [](json& d) { d["stations"][0]["captures"][0]["joints_deg"] = "0"; }},
      {"two sources",
       [](json& d) { d["stations"][0]["captures"][0]["image"] = "a.png"; }},
      {"no source", [](json& d) { d["stations"][0]["captures"][0].erase("points"); }},
      {"two poses",
       [](json& d) { d["stations"][0]["captures"][0]["joints"] = {0, 0, 0, 0, 0, 0}; }},
      {"unknown capture key", [](json& d) { d["stations"][0]["captures"][0]["joint_deg"] = 1; }},
      {"point with 2 numbers", [](json& d) { d["stations"][0]["captures"][0]["points"][0] = {1, 2}; }},
      {"non-integer id", [](json& d) { d["stations"][0]["captures"][0]["points"][0][0] = 1.5; }},
      {"empty stations", [](json& d) { d["stations"] = json::array(); }},
      {"empty captures", [](json& d) { d["stations"][0]["captures"] = json::array(); }},
      {"target without points or definition", [](json& d) { d["target"] = {{"plugin", "x"}}; }},
      {"definition without plugin", [](json& d) { d["target"] = {{"definition", "t.json"}}; }},
      {"zero weight",
       [](json& d) { d["stations"][0]["captures"][0]["weights"] = {1, 1, 1, 1, 0, 1, 1, 1, 1}; }},
      {"cloud .xyz",
       [](json& d) {
         json& c = d["stations"][0]["captures"][0];
         c.erase("points");
         c["cloud"] = "scan.xyz";
       }},
      {"image size of 3", [](json& d) { d["sensor"]["image_size_px"] = {1, 2, 3}; }},
      {"flange pose without gamma",
       [](json& d) {
         json& c = d["stations"][0]["captures"][0];
         c.erase("joints_deg");
         c["flange_pose"] = {{"tx", 0}, {"ty", 0}, {"tz", 0}, {"alpha_deg", 0}, {"beta_deg", 0}};
       }},
      {"calibration typo", [](json& d) { d["calibration"] = {{"fixed", {"camera.sy"}}}; }},
  };
  const std::filesystem::path folder = dataset_test::ScratchFolder();
  for (const Case& c : cases) {
    json document = minimal;
    c.spoil(document);
    EXPECT_NE(validator.Check(document, Schema(), ""), "") << "schema accepts: " << c.name;
    const std::string path = dataset_test::WriteText(folder / "spoiled.json", document.dump());
    EXPECT_FALSE(LoadDataset(path).ok()) << "loader accepts: " << c.name;
  }
}

}  // namespace
}  // namespace robocal
