// One test per error path of the dataset loader (libcal/src/dataset*.cc)
// that tests/test_dataset.cc does not already cover: a minimal bad dataset,
// and a one-line message "<file>: <json.path>: expected ..." naming the
// field (docs/dataset-format.md "Errors").
//
// Error paths of the loader and where they are tested (D = test_dataset.cc,
// E = this file):
//   dataset.cc        cannot open (D), not JSON (D), top level not an object (D),
//                     unknown top-level key (D), format (D, E: missing),
//                     version (D, E: a string), required section (D),
//                     description not a string (E), image_size_px needed (D),
//                     distortion needed (E), target.plugin for images (E),
//                     point id not a control point (D);
//                     ReadExistingFile: missing file (D), not a regular file (E)
//   dataset_sections  sensor not an object (E), sensor.plugin (D),
//                     image_size_px shape (E) and elements (D, E),
//                     distortion not a string (E), start not an object (E),
//                     start value (E); target: unknown key (E), neither
//                     definition nor points (D), plugin not a string (E),
//                     definition without plugin (E, twice), definition file (D),
//                     control_points empty / not an array (E), control point
//                     shape (E), id (E), coordinate (E), object form: unknown
//                     key, missing field, radius (E), duplicate id (D, E:
//                     object form); calibration: unknown key (E), fix not a
//                     list (E), free element (E), fixed and free (D)
//   dataset_stations  joints count / type (D), joint element (E), flange_pose:
//                     missing field (D), unknown key (E), not an object (E);
//                     points: not an array (E), point shape (E), id (E),
//                     coordinate (D), duplicate id (D); sources (D); cloud:
//                     missing file (E), extension (D); weights: with an image
//                     (E), count (D), value (D); capture: unknown key (D),
//                     poses (D), joints after flange_pose (E), flange_pose
//                     after joints (D), joints without robot (D), time_s (E: type, range),
//                     cloud after points (D), points after cloud (E);
//                     stations: empty (D), not an array (E), unknown key (E),
//                     name (E), captures empty (D) or missing (E)
//   dataset_robot     inline robot (D), neither object nor string (E),
//                     robot file missing (D), unreadable robot file (E),
//                     unknown name (D)
#include <cstdint>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "dataset_test_util.h"
#include "robocal/dataset.h"

namespace robocal {
namespace {

using dataset_test::ReadJsonFile;
using dataset_test::ScratchFolder;
using dataset_test::TestDataFile;
using dataset_test::WriteText;
using nlohmann::json;

class DatasetLoaderErrors : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = ScratchFolder();
    dataset_ = ReadJsonFile(TestDataFile("minimal_points_dataset.json"));
    ASSERT_TRUE(LoadDataset(WriteText(folder_ / "good.json", dataset_.dump())).ok());
  }

  json& Capture(int k) { return dataset_["stations"][0]["captures"][k]; }

  // Loads `document` and checks "<file>: <json_path>: ...<expectation>...".
  void ExpectError(const json& document, const std::string& json_path,
                   const std::string& expectation) {
    const std::string path = WriteText(folder_ / "bad.json", document.dump(2));
    const StatusOr<Dataset> dataset = LoadDataset(path);
    ASSERT_FALSE(dataset.ok()) << "loaded although " << json_path << " is bad";
    const std::string& message = dataset.message();
    EXPECT_EQ(message.rfind(path + ": ", 0), 0u) << message;
    EXPECT_NE(message.find(": " + json_path + ": "), std::string::npos)
        << "does not name " << json_path << ": " << message;
    EXPECT_NE(message.find(expectation), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }

  void ExpectError(const std::string& json_path, const std::string& expectation) {
    ExpectError(dataset_, json_path, expectation);
  }

  // A target definition file that exists (its content is the plugin's business).
  std::string DefinitionFile() { return WriteText(folder_ / "plate.json", "{}"); }

  std::filesystem::path folder_;
  json dataset_;
};

// --- dataset.cc -------------------------------------------------------------

TEST_F(DatasetLoaderErrors, MissingFormat) {
  dataset_.erase("format");
  ExpectError("format", "expected the string \"robocal-dataset\", got nothing");
}

TEST_F(DatasetLoaderErrors, VersionAsString) {
  dataset_["version"] = "1";
  ExpectError("version", "expected the number 1");
}

TEST_F(DatasetLoaderErrors, DescriptionNotAString) {
  dataset_["description"] = 42;
  ExpectError("description", "expected a string, got the number 42");
}

TEST_F(DatasetLoaderErrors, DistortionNeededForPixels) {
  dataset_["sensor"].erase("distortion");
  ExpectError("sensor.distortion", "expected the distortion model");
}

TEST_F(DatasetLoaderErrors, ImageCapturesNeedATargetPlugin) {
  WriteText(folder_ / "images" / "0000.pgm", "P5 1 1 255\n\x80");
  Capture(0).erase("points");
  Capture(0)["image"] = "images/0000.pgm";
  ExpectError("target.plugin", "expected the target plugin that detects the control points");
}

TEST_F(DatasetLoaderErrors, ReferencedPathIsAFolder) {
  std::filesystem::create_directories(folder_ / "images" / "folder.png");
  dataset_["target"]["plugin"] = "halcon_circles";
  Capture(1).erase("points");
  Capture(1)["image"] = "images/folder.png";
  ExpectError("stations[0].captures[1].image", "expected a regular file");
}

// --- physical checks (issue 11 item 2) ---------------------------------------

// A PNG header of width x height (signature and IHDR only; the loader reads no more).
std::string PngHeader(std::uint32_t width, std::uint32_t height) {
  std::string bytes = "\x89PNG\r\n\x1a\n";
  bytes += std::string("\0\0\0\x0dIHDR", 8);
  for (const std::uint32_t value : {width, height}) {
    for (int shift = 24; shift >= 0; shift -= 8) bytes += static_cast<char>((value >> shift) & 0xff);
  }
  bytes += std::string("\x08\0\0\0\0\0\0\0\0", 9);
  return bytes;
}

TEST_F(DatasetLoaderErrors, PointFarOutsideTheImage) {
  Capture(1)["points"][2] = {2, -5000.0, 99999.0};
  ExpectError("stations[0].captures[1].points[2]", "expected a point inside the image of 1280 x 1024 px");
}

TEST_F(DatasetLoaderErrors, PointsJustOutsideTheImageWithinTheMarginLoad) {
  Capture(1)["points"][2] = {2, -10.0, 1030.0};
  const std::string path = WriteText(folder_ / "margin.json", dataset_.dump(2));
  EXPECT_TRUE(LoadDataset(path).ok()) << LoadDataset(path).message();
}

TEST_F(DatasetLoaderErrors, ImageOfAnotherSize) {
  WriteText(folder_ / "images" / "small.png", PngHeader(640, 512));
  dataset_["target"]["plugin"] = "halcon_circles";
  Capture(1).erase("points");
  Capture(1)["image"] = "images/small.png";
  ExpectError("stations[0].captures[1].image", "1280 x 1024 px (" + (folder_ / "images" / "small.png").string() +
                                                   " is 640 x 512 px)");
}

TEST_F(DatasetLoaderErrors, ImageOfTheRightSizeLoads) {
  WriteText(folder_ / "images" / "right.png", PngHeader(1280, 1024));
  dataset_["target"]["plugin"] = "halcon_circles";
  Capture(1).erase("points");
  Capture(1)["image"] = "images/right.png";
  const std::string path = WriteText(folder_ / "right.json", dataset_.dump(2));
  EXPECT_TRUE(LoadDataset(path).ok()) << LoadDataset(path).message();
}

TEST_F(DatasetLoaderErrors, PngFileThatIsText) {
  WriteText(folder_ / "images" / "text.png", "not an image\n");
  dataset_["target"]["plugin"] = "halcon_circles";
  Capture(1).erase("points");
  Capture(1)["image"] = "images/text.png";
  ExpectError("stations[0].captures[1].image", "expected a PNG image");
}

TEST_F(DatasetLoaderErrors, JointReadingOutsideTheLimits) {
  Capture(2)["joints_deg"][3] = 1e6;
  ExpectError("stations[0].captures[2].joints_deg[3]",
              "expected a reading of joint 4 within its limits [-360, 360] deg (robot ur5e), got the number 1000000");
}

TEST_F(DatasetLoaderErrors, JointReadingInRadiansOutsideTheDefaultLimits) {
  json robot = ReadJsonFile(TestDataFile("../../share/robots/ur5e.json"));
  for (json& joint : robot["joints"]) joint.erase("limits_deg");  // default: +-2 pi
  dataset_["robot"] = robot;
  Capture(0).erase("joints_deg");
  Capture(0)["joints"] = {0.1, -1.0, 7.0, 0.0, 0.0, 0.0};
  ExpectError("stations[0].captures[0].joints[2]", "within its limits [-6.28319, 6.28319] rad");
}

TEST_F(DatasetLoaderErrors, JointLimitsOfTheRobotFile) {
  json robot = ReadJsonFile(TestDataFile("../../share/robots/ur5e.json"));
  robot["joints"][0]["limits_deg"] = {-5, 5};
  dataset_["robot"] = robot;
  ExpectError("stations[0].captures[0].joints_deg[0]", "within its limits [-5, 5] deg");
  robot["joints"][0]["limits_deg"] = {5, -5};
  dataset_["robot"] = robot;
  ExpectError("robot.joints[0].limits_deg", "expected [min, max] with min < max");
}

TEST_F(DatasetLoaderErrors, NumberTooLargeForADouble) {
  std::string text = dataset_.dump(2);
  const std::string sx = "\"sx\": 5.2e-06";
  ASSERT_NE(text.find(sx), std::string::npos);
  text.replace(text.find(sx), sx.size(), "\"sx\": 1e400");
  const std::string path = WriteText(folder_ / "overflow.json", text);
  const StatusOr<Dataset> dataset = LoadDataset(path);
  ASSERT_FALSE(dataset.ok());
  EXPECT_EQ(dataset.message().rfind(path + ": not valid JSON: number overflow", 0), 0u) << dataset.message();
}

TEST_F(DatasetLoaderErrors, ImageSizeAboveTheLimit) {
  dataset_["sensor"]["image_size_px"] = {20001, 1024};
  ExpectError("sensor.image_size_px", "expected [width, height] of at most 20000 px each");
}

// --- sensor -----------------------------------------------------------------

TEST_F(DatasetLoaderErrors, SensorNotAnObject) {
  dataset_["sensor"] = "camera";
  ExpectError("sensor", "expected an object, got the string \"camera\"");
}

TEST_F(DatasetLoaderErrors, ImageSizeNotAPair) {
  dataset_["sensor"]["image_size_px"] = 1280;
  ExpectError("sensor.image_size_px", "expected [width, height] in pixels, got the number 1280");
  dataset_["sensor"]["image_size_px"] = {1280, 1024, 3};
  ExpectError("sensor.image_size_px", "expected [width, height] in pixels, got an array of 3");
}

TEST_F(DatasetLoaderErrors, ImageHeightNotPositive) {
  dataset_["sensor"]["image_size_px"] = {1280, 0};
  ExpectError("sensor.image_size_px[1]", "expected a positive integer, got the number 0");
}

TEST_F(DatasetLoaderErrors, DistortionNotAString) {
  dataset_["sensor"]["distortion"] = 2;
  ExpectError("sensor.distortion", "expected a non-empty string, got the number 2");
}

TEST_F(DatasetLoaderErrors, StartNotAnObject) {
  dataset_["sensor"]["start"] = {0.008, 0};
  ExpectError("sensor.start", "expected an object of start values by parameter name");
}

TEST_F(DatasetLoaderErrors, StartValueNotANumber) {
  dataset_["sensor"]["start"]["c"] = "8 mm";
  ExpectError("sensor.start.c", "expected a number, got the string \"8 mm\"");
}

// --- target -----------------------------------------------------------------

TEST_F(DatasetLoaderErrors, TargetUnknownKey) {
  dataset_["target"]["definitions"] = "plate.json";
  ExpectError("target.definitions", "expected one of the keys plugin, definition, control_points");
}

TEST_F(DatasetLoaderErrors, TargetPluginEmpty) {
  dataset_["target"]["plugin"] = "";
  ExpectError("target.plugin", "expected a non-empty string");
}

// The plugin reads the definition file: a definition without a plugin is an
// error, with or without explicit control points next to it.
TEST_F(DatasetLoaderErrors, DefinitionWithoutPlugin) {
  DefinitionFile();
  dataset_["target"] = {{"definition", "plate.json"}};
  ExpectError("target.plugin", "expected the plugin that reads target.definition, got nothing");
}

TEST_F(DatasetLoaderErrors, DefinitionWithControlPointsButWithoutPlugin) {
  DefinitionFile();
  dataset_["target"]["definition"] = "plate.json";
  ExpectError("target.plugin", "expected the plugin that reads target.definition");
  // With the plugin the same dataset loads.
  dataset_["target"]["plugin"] = "halcon_circles";
  const StatusOr<Dataset> loaded = LoadDataset(WriteText(folder_ / "fixed.json", dataset_.dump()));
  ASSERT_TRUE(loaded.ok()) << loaded.message();
  EXPECT_EQ(loaded->target.definition_file, (folder_ / "plate.json").string());
}

TEST_F(DatasetLoaderErrors, ControlPointsEmptyOrNotAnArray) {
  dataset_["target"]["control_points"] = json::array();
  ExpectError("target.control_points", "expected a non-empty array of control points");
  dataset_["target"]["control_points"] = {{"id", 0}};
  ExpectError("target.control_points", "expected a non-empty array of control points");
}

TEST_F(DatasetLoaderErrors, ControlPointOfThreeNumbers) {
  dataset_["target"]["control_points"][1] = {1, 0.04, 0.0};
  ExpectError("target.control_points[1]", "expected [id, x, y, z] (metres), got an array of 3");
}

TEST_F(DatasetLoaderErrors, ControlPointNeitherArrayNorObject) {
  dataset_["target"]["control_points"][0] = "0 0 0 0";
  ExpectError("target.control_points[0]",
              "expected [id, x, y, z] (metres) or {\"id\", \"x\", \"y\", \"z\", \"radius\"}");
}

TEST_F(DatasetLoaderErrors, ControlPointIdNotAnInteger) {
  dataset_["target"]["control_points"][2][0] = 2.5;
  ExpectError("target.control_points[2][0]", "expected an integer, got the number 2.5");
}

TEST_F(DatasetLoaderErrors, ControlPointCoordinateNotANumber) {
  dataset_["target"]["control_points"][3][2] = nullptr;
  ExpectError("target.control_points[3][2]", "expected a number, got null");
}

TEST_F(DatasetLoaderErrors, ControlPointObjectWithUnknownKey) {
  dataset_["target"]["control_points"][0] = {{"id", 0}, {"x", 0}, {"y", 0}, {"z", 0}, {"w", 1}};
  ExpectError("target.control_points[0].w", "expected one of the keys id, x, y, z, radius");
}

TEST_F(DatasetLoaderErrors, ControlPointObjectWithoutZ) {
  dataset_["target"]["control_points"][0] = {{"id", 0}, {"x", 0}, {"y", 0}};
  ExpectError("target.control_points[0].z", "expected a number, got nothing");
}

TEST_F(DatasetLoaderErrors, ControlPointRadiusNotPositive) {
  dataset_["target"]["control_points"][0] = {
      {"id", 0}, {"x", 0}, {"y", 0}, {"z", 0}, {"radius", -0.002}};
  ExpectError("target.control_points[0].radius", "expected a positive number");
}

TEST_F(DatasetLoaderErrors, DuplicateControlPointIdInObjectForm) {
  dataset_["target"]["control_points"][1] = {{"id", 0}, {"x", 0.04}, {"y", 0}, {"z", 0}};
  ExpectError("target.control_points[1].id",
              "expected a control point id not used before (also at target.control_points[0])");
}

// --- calibration ------------------------------------------------------------

TEST_F(DatasetLoaderErrors, CalibrationUnknownKey) {
  dataset_["calibration"] = {{"fixed", {"camera.sy"}}};
  ExpectError("calibration.fixed", "expected one of the keys fix, free");
}

TEST_F(DatasetLoaderErrors, CalibrationFixNotAList) {
  dataset_["calibration"] = {{"fix", "camera.sy"}};
  ExpectError("calibration.fix", "expected an array of strings, got the string");
}

TEST_F(DatasetLoaderErrors, CalibrationFreeElementEmpty) {
  dataset_["calibration"] = {{"free", {"camera.sy", ""}}};
  ExpectError("calibration.free[1]", "expected a non-empty string");
}

// --- stations and captures --------------------------------------------------

TEST_F(DatasetLoaderErrors, JointReadingNotANumber) {
  Capture(0).erase("joints_deg");
  Capture(0)["joints"] = {0.1, 0.2, "0.3", 0.4, 0.5, 0.6};
  ExpectError("stations[0].captures[0].joints[2]", "expected a number, got the string \"0.3\"");
}

TEST_F(DatasetLoaderErrors, FlangePoseUnknownKeyOrNotAnObject) {
  json document = ReadJsonFile(TestDataFile("hand_eye_only_dataset.json"));
  json& pose = document["stations"][0]["captures"][0]["flange_pose"];
  pose["alpha"] = 1.0;
  ExpectError(document, "stations[0].captures[0].flange_pose.alpha", "expected one of the keys tx");
  pose = {0.5, 0, 0.5, 180, 0, 0};
  ExpectError(document, "stations[0].captures[0].flange_pose", "expected an object");
}

TEST_F(DatasetLoaderErrors, JointsAfterFlangePoses) {
  json document = ReadJsonFile(TestDataFile("hand_eye_only_dataset.json"));
  document["robot"] = "ur5e";
  json& capture = document["stations"][0]["captures"][1];
  capture.erase("flange_pose");
  capture["joints_deg"] = {10, -100, -80, -90, 90, 0};
  ExpectError(document, "stations[0].captures[1].joints_deg",
              "expected a flange_pose like stations[0].captures[0] (all captures of a dataset "
              "must agree), got joints_deg");
}

TEST_F(DatasetLoaderErrors, PointsNotAnArray) {
  Capture(0)["points"] = {{"0", {516.9, 635.1}}};
  ExpectError("stations[0].captures[0].points", "expected an array of points [id, x_px, y_px]");
}

TEST_F(DatasetLoaderErrors, PointWithTwoNumbers) {
  Capture(1)["points"][0] = {0, 516.9};
  ExpectError("stations[0].captures[1].points[0]", "expected [id, x_px, y_px], got an array of 2");
}

TEST_F(DatasetLoaderErrors, PointIdNotAnInteger) {
  Capture(1)["points"][2][0] = 1.5;
  ExpectError("stations[0].captures[1].points[2][0]", "expected an integer, got the number 1.5");
}

TEST_F(DatasetLoaderErrors, MissingCloudFile) {
  json document = ReadJsonFile(TestDataFile("cloud_dataset.json"));
  // Paths of the example are relative to tests/data; make them absolute here.
  document["target"]["definition"] = TestDataFile("../../share/targets/frustum_wedge.json");
  document["stations"][0]["captures"][0]["cloud"] = TestDataFile("clouds/scan_000.ply");
  document["stations"][0]["captures"][1]["cloud"] = "clouds/absent.pcd";
  ExpectError(document, "stations[0].captures[1].cloud",
              "expected an existing file, got \"clouds/absent.pcd\"");
}

TEST_F(DatasetLoaderErrors, PointsAfterClouds) {
  json document = ReadJsonFile(TestDataFile("cloud_dataset.json"));
  document["target"]["definition"] = TestDataFile("../../share/targets/frustum_wedge.json");
  document["stations"][0]["captures"][0]["cloud"] = TestDataFile("clouds/scan_000.ply");
  json& second = document["stations"][0]["captures"][1];
  second.erase("cloud");
  second["points"] = {{0, 100.0, 200.0}};
  ExpectError(document, "stations[0].captures[1]",
              "expected a cloud like stations[0].captures[0] (one sensor: all captures are "
              "images/points or all are clouds), got image observations");
}

TEST_F(DatasetLoaderErrors, WeightsWithAnImage) {
  WriteText(folder_ / "images" / "0000.pgm", "P5 1 1 255\n\x80");
  dataset_["target"]["plugin"] = "halcon_circles";
  Capture(0).erase("points");
  Capture(0)["image"] = "images/0000.pgm";
  Capture(0)["weights"] = {1, 1};
  ExpectError("stations[0].captures[0].weights",
              "expected weights only together with \"points\", got them with \"image\"");
}

TEST_F(DatasetLoaderErrors, TimeNotANumber) {
  Capture(2)["time_s"] = "noon";
  ExpectError("stations[0].captures[2].time_s", "expected a number, got the string \"noon\"");
}

// Issue 25, item 5: time_s 1e300 ended in "internal error: ... check
// failed" deep in the discovery's time effects; it is refused where it enters.
TEST_F(DatasetLoaderErrors, TimeOutOfRange) {
  Capture(2)["time_s"] = 1e300;
  ExpectError("stations[0].captures[2].time_s",
              "expected a time stamp within +-1e9 s (about 32 years), got the number 1e+300");
  Capture(2)["time_s"] = -2e9;
  ExpectError("stations[0].captures[2].time_s", "expected a time stamp within +-1e9 s");
}

TEST_F(DatasetLoaderErrors, StationsNotAnArray) {
  dataset_["stations"] = {{"captures", dataset_["stations"][0]["captures"]}};
  ExpectError("stations", "expected a non-empty array of stations");
}

TEST_F(DatasetLoaderErrors, StationUnknownKey) {
  dataset_["stations"][0]["capture"] = json::array();
  ExpectError("stations[0].capture", "expected one of the keys name, captures");
}

TEST_F(DatasetLoaderErrors, StationNameNotAString) {
  dataset_["stations"][0]["name"] = 7;
  ExpectError("stations[0].name", "expected a non-empty string, got the number 7");
}

TEST_F(DatasetLoaderErrors, StationWithoutCaptures) {
  dataset_["stations"][0].erase("captures");
  ExpectError("stations[0].captures", "expected a non-empty array of captures, got nothing");
}

// --- robot ------------------------------------------------------------------

TEST_F(DatasetLoaderErrors, RobotNeitherNameNorObject) {
  dataset_["robot"] = 5;
  ExpectError("robot", "expected a model name of share/robots/ (e.g. \"ur5e\"), a robot file (.json "
                       "or .urdf), {\"urdf\": file, \"tip_link\": link} or an inline robot object, got "
                       "the number 5");
}

// Robots from URDF (docs/dataset-format.md "Robot"): the object form checks
// its keys and its file; the URDF's own errors follow the dataset's path.
TEST_F(DatasetLoaderErrors, UrdfRobotObject) {
  dataset_["robot"] = {{"urdf", "arm.urdf"}, {"tip", "tool0"}};
  ExpectError("robot.tip", "unknown key");
  dataset_["robot"] = {{"urdf", "missing.urdf"}};
  ExpectError("robot.urdf", "expected an existing file, got \"missing.urdf\"");
  WriteText(folder_ / "arm.urdf", "<robot name=\"arm\"><link name=\"base\"/></robot>");
  dataset_["robot"] = {{"urdf", "arm.urdf"}, {"tip_link", "tool0"}};
  ExpectError("robot", "arm.urdf: tip_link \"tool0\": expected a link of the file");
  dataset_["robot"] = "arm.urdf";
  ExpectError("robot", "arm.urdf: the chain \"base\" -> \"base\" has 0 moving joints: expected 1 to 8");
}

TEST_F(DatasetLoaderErrors, UnreadableRobotFile) {
  WriteText(folder_ / "robots" / "broken.json", "{\"name\": ");
  dataset_["robot"] = "robots/broken.json";
  const std::string path = WriteText(folder_ / "bad.json", dataset_.dump(2));
  const StatusOr<Dataset> dataset = LoadDataset(path);
  ASSERT_FALSE(dataset.ok());
  // The dataset and its field first, then the robot file's own message.
  EXPECT_EQ(dataset.message().rfind(path + ": robot: ", 0), 0u) << dataset.message();
  EXPECT_NE(dataset.message().find("broken.json"), std::string::npos) << dataset.message();
  EXPECT_EQ(dataset.message().find('\n'), std::string::npos) << dataset.message();
}

}  // namespace
}  // namespace robocal
