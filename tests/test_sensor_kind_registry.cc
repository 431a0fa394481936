// The sensor-kind registry (robocal/sensor_kind_registry.h): a kind
// registered by this file alone is found by its dataset format, its scenario
// format (a file, or a name in its scenario folder) and its importer's name;
// other files (a robocal-dataset, a nested "format", a missing file, no
// JSON) find no kind.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "robocal/sensor_kind_registry.h"

namespace robocal {
namespace {

namespace fs = std::filesystem;

std::string TestKindScenarioFolder() {
  return (fs::temp_directory_path() / "robocal_test_sensor_kind_scenarios").string();
}

SensorKindEntry TestSensorKind() {
  SensorKindEntry kind;
  kind.name = "test_kind";
  kind.dataset_format = "robocal-test-kind";
  kind.scenario_format = "robocal-test-kind-scenario";
  kind.scenario_folder = TestKindScenarioFolder();
  kind.help_examples = {"robocal simulate --scenario test_kind_cell --out d"};
  kind.importers = {{"test-kind-csv", "a test format", [](const KindImportRequest& request) {
                       return StatusOr<KindImport>(KindImport{"{}", {request.input}});
                     }}};
  return kind;
}

ROBOCAL_REGISTER_SENSOR_KIND(TestSensorKind);

std::string WriteFile(const std::string& folder, const std::string& name, const std::string& text) {
  fs::create_directories(folder);
  const std::string path = folder + "/" + name;
  std::ofstream(path) << text;
  return path;
}

std::string Folder(const std::string& test) {
  const fs::path folder = fs::temp_directory_path() / ("robocal_sensor_kind_" + test);
  fs::remove_all(folder);
  return folder.string();
}

TEST(SensorKindRegistry, TheRegisteredKindIsListed) {
  bool found = false;
  for (const SensorKindEntry& kind : SensorKinds()) found = found || kind.name == "test_kind";
  EXPECT_TRUE(found);
}

TEST(SensorKindRegistry, FindsTheKindOfADatasetByItsFormat) {
  const std::string folder = Folder("dataset");
  const std::string own = WriteFile(folder, "own.json", R"({"format": "robocal-test-kind", "version": 1})");
  const SensorKindEntry* kind = FindSensorKindOfDataset(own);
  ASSERT_NE(kind, nullptr);
  EXPECT_EQ(kind->name, "test_kind");
  EXPECT_EQ(FindSensorKindOfDataset(WriteFile(folder, "camera.json", R"({"format": "robocal-dataset"})")),
            nullptr);
  // Only the top-level "format" counts, wherever it stands.
  const std::string late = WriteFile(
      folder, "late.json", R"({"a": [1, {"format": "x"}, [true, null]], "b": 2.5, "format": "robocal-test-kind"})");
  EXPECT_NE(FindSensorKindOfDataset(late), nullptr);
  EXPECT_EQ(FindSensorKindOfDataset(WriteFile(folder, "nested.json",
                                              R"({"robot": {"format": "robocal-test-kind"}, "format": 3})")),
            nullptr);
  EXPECT_EQ(FindSensorKindOfDataset(WriteFile(folder, "broken.json", "{\"format\": ")), nullptr);
  EXPECT_EQ(FindSensorKindOfDataset(WriteFile(folder, "list.json", "[1, 2]")), nullptr);
  EXPECT_EQ(FindSensorKindOfDataset(folder + "/missing.json"), nullptr);
  EXPECT_EQ(FindSensorKindOfDataset(folder), nullptr);  // a folder
  fs::remove_all(folder);
}

TEST(SensorKindRegistry, FindsAScenarioByFileAndByNameInTheKindsFolder) {
  const std::string folder = Folder("scenario");
  const std::string file =
      WriteFile(folder, "cell.json", R"({"format": "robocal-test-kind-scenario"})");
  KindScenario scenario = FindKindScenario(file);
  ASSERT_NE(scenario.kind, nullptr);
  EXPECT_EQ(scenario.path, file);

  const std::string named = WriteFile(TestKindScenarioFolder(), "test_kind_cell.json",
                                      R"({"format": "robocal-test-kind-scenario"})");
  scenario = FindKindScenario("test_kind_cell");
  ASSERT_NE(scenario.kind, nullptr);
  EXPECT_EQ(scenario.kind->name, "test_kind");
  EXPECT_EQ(scenario.path, named);
  EXPECT_EQ(FindKindScenario("test_kind_cell.json").path, named);

  // A camera scenario of share/scenarios, another format, an unknown name: no kind.
  EXPECT_EQ(FindKindScenario("paper_camera").kind, nullptr);
  EXPECT_EQ(FindKindScenario(WriteFile(folder, "other.json", R"({"format": "robocal-scenario"})")).kind,
            nullptr);
  EXPECT_EQ(FindKindScenario("no_such_scenario").kind, nullptr);
  fs::remove_all(folder);
  fs::remove_all(TestKindScenarioFolder());
}

TEST(SensorKindRegistry, FindsAnImporterByItsFormatName) {
  const KindImporter* importer = FindKindImporter("test-kind-csv");
  ASSERT_NE(importer, nullptr);
  const StatusOr<KindImport> imported = importer->run({"in.csv", "out.json", ""});
  ASSERT_TRUE(imported.ok());
  EXPECT_EQ(imported->lines.at(0), "in.csv");
  EXPECT_EQ(FindKindImporter("industrial-calibration"), nullptr);
}

}  // namespace
}  // namespace robocal
