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
#include "support/json_schema_subset.h"
#include "robocal/dataset.h"

namespace robocal {
namespace {

using dataset_test::ReadJsonFile;
using dataset_test::TestDataFile;
using nlohmann::json;
using test_support::SchemaSubsetValidator;

const json& Schema() {
  static const json schema = ReadJsonFile(TestDataFile("../../docs/dataset.schema.json"));
  return schema;
}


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
