// Dataset format v1: loading the examples of tests/data, and one-line errors
// naming file, JSON path and expectation for every kind of bad input
// (docs/dataset-format.md "Errors").
#include "robocal/dataset.h"

#include <cmath>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "dataset_test_util.h"

namespace robocal {
namespace {

using dataset_test::ReadJsonFile;
using dataset_test::ScratchFolder;
using dataset_test::TestDataFile;
using dataset_test::WriteText;
using nlohmann::json;

constexpr double kDegree = M_PI / 180.0;

TEST(DatasetLoad, MinimalPointsDatasetLoads) {
  const std::string path = TestDataFile("minimal_points_dataset.json");
  const StatusOr<Dataset> dataset = LoadDataset(path);
  ASSERT_TRUE(dataset.ok()) << dataset.message();
  EXPECT_TRUE(std::filesystem::path(dataset->path).is_absolute());
  EXPECT_EQ(std::filesystem::path(dataset->path).filename(), "minimal_points_dataset.json");
  EXPECT_EQ(dataset->robot.name, "ur5e");
  EXPECT_EQ(dataset->robot.NumJoints(), 6);
  EXPECT_EQ(dataset->sensor.plugin, "camera");
  EXPECT_EQ(dataset->sensor.image_width, 1280);
  EXPECT_EQ(dataset->sensor.image_height, 1024);
  EXPECT_EQ(dataset->sensor.distortion, "division");
  EXPECT_EQ(dataset->sensor.start.at("c"), 0.008);
  EXPECT_EQ(dataset->sensor.start.at("sx"), 5.2e-6);
  EXPECT_EQ(json::parse(dataset->sensor.config_json).at("plugin"), "camera");
  ASSERT_EQ(dataset->target.control_points.size(), 9u);
  EXPECT_EQ(dataset->target.control_points[5].id, 5);
  EXPECT_EQ(dataset->target.control_points[5].p_w.x(), 0.08);
  EXPECT_EQ(dataset->target.control_points[5].p_w.y(), 0.04);
  ASSERT_EQ(dataset->stations.size(), 1u);
  EXPECT_EQ(dataset->stations[0].name, "plate");
  EXPECT_EQ(dataset->NumCaptures(), 3);
  EXPECT_EQ(dataset->NumPoints(), 27);
  EXPECT_FALSE(dataset->HandEyeOnly());
  const Capture& capture = dataset->stations[0].captures[1];
  EXPECT_EQ(capture.source, ObservationSource::kPoints);
  ASSERT_TRUE(capture.joints.has_value());
  ASSERT_EQ(capture.joints->size(), 6u);
  EXPECT_DOUBLE_EQ((*capture.joints)[0], 13.0 * kDegree);  // joints_deg -> rad
  EXPECT_DOUBLE_EQ((*capture.joints)[1], -97.0 * kDegree);
  EXPECT_FALSE(capture.T_b_t.has_value());
  EXPECT_EQ(capture.points[2].id, 2);
  EXPECT_EQ(capture.points[2].p_i.x(), 853.556627);
  EXPECT_EQ(capture.points[2].p_i.y(), 574.175124);
}

TEST(DatasetLoad, HandEyeOnlyDatasetNeedsNoRobot) {
  const StatusOr<Dataset> dataset = LoadDataset(TestDataFile("hand_eye_only_dataset.json"));
  ASSERT_TRUE(dataset.ok()) << dataset.message();
  EXPECT_TRUE(dataset->HandEyeOnly());
  EXPECT_EQ(dataset->robot.NumJoints(), 0);
  const Capture& capture = dataset->stations[0].captures[0];
  ASSERT_TRUE(capture.T_b_t.has_value());
  EXPECT_FALSE(capture.joints.has_value());
  ASSERT_TRUE(capture.time_s.has_value());
  EXPECT_EQ(*capture.time_s, 0.0);
  EXPECT_EQ(*dataset->stations[0].captures[2].time_s, 4.0);
  // flange_pose = (tx, ty, tz, alpha_deg, beta_deg, gamma_deg), R = Rx Ry Rz (eq. 1).
  Pose6d pose;
  pose << 0.580253516246, -0.033042016799, 0.48144329503, 180.0 * kDegree, 0.0, 80.0 * kDegree;
  const Rigid3d expected = RigidFromPose(pose);
  EXPECT_LT((capture.T_b_t->rotation - expected.rotation).norm(), 1e-15);
  EXPECT_LT((capture.T_b_t->translation - expected.translation).norm(), 1e-15);
}

TEST(DatasetLoad, CloudDatasetResolvesPathsAgainstTheDatasetFolder) {
  const StatusOr<Dataset> dataset = LoadDataset(TestDataFile("cloud_dataset.json"));
  ASSERT_TRUE(dataset.ok()) << dataset.message();
  EXPECT_EQ(dataset->robot.name, "ur3e");
  EXPECT_EQ(dataset->sensor.plugin, "structured_light");
  EXPECT_EQ(dataset->sensor.image_width, 0);
  const std::filesystem::path data(dataset->base_dir);
  const Capture& first = dataset->stations[0].captures[0];
  EXPECT_EQ(first.source, ObservationSource::kCloud);
  EXPECT_EQ(first.cloud_file, (data / "clouds" / "scan_000.ply").string());
  EXPECT_EQ(dataset->stations[0].captures[1].cloud_file, (data / "clouds/scan_001.pcd").string());
  EXPECT_EQ(*dataset->stations[0].captures[1].time_s, 1.5);
  EXPECT_EQ(dataset->target.plugin, "cad_frustum");
  EXPECT_EQ(dataset->target.definition_file,
            (data / "../../share/targets/frustum_wedge.json").lexically_normal().string());
  EXPECT_EQ(dataset->options.fix, std::vector<std::string>{"joint2.beta"});
  EXPECT_EQ(dataset->options.free, std::vector<std::string>{"joint1.theta"});
}

// A linear track: joints_deg holds degrees for revolute joints and
// millimetres for prismatic ones; joints holds SI (rad, m).
TEST(DatasetLoad, JointsDegUsesMillimetresForPrismaticJoints) {
  const std::filesystem::path folder = ScratchFolder();
  json document = ReadJsonFile(TestDataFile("minimal_points_dataset.json"));
  document["robot"] = "ur5e_on_linear_track";
  json& captures = document["stations"][0]["captures"];
  captures[0]["joints_deg"] = {250, 10, -100, -80, -90, 90, 0};
  captures[1].erase("joints_deg");
  captures[1]["joints"] = {0.25, 0.1, -1.7, -1.4, -1.6, 1.5, 0.05};
  captures[2]["joints_deg"] = {-30, 7, -103, -77, -87, 93, -3};
  const StatusOr<Dataset> dataset = LoadDataset(WriteText(folder / "track.json", document.dump()));
  ASSERT_TRUE(dataset.ok()) << dataset.message();
  ASSERT_EQ(dataset->robot.NumPrismatic(), 1);
  const std::vector<double>& q0 = *dataset->stations[0].captures[0].joints;
  EXPECT_DOUBLE_EQ(q0[0], 0.25);
  EXPECT_DOUBLE_EQ(q0[1], 10.0 * kDegree);
  EXPECT_EQ((*dataset->stations[0].captures[1].joints)[0], 0.25);
  EXPECT_EQ((*dataset->stations[0].captures[1].joints)[2], -1.7);
  EXPECT_DOUBLE_EQ((*dataset->stations[0].captures[2].joints)[0], -0.03);
}

TEST(DatasetLoad, InlineRobotAndRobotFile) {
  const std::filesystem::path folder = ScratchFolder();
  json document = ReadJsonFile(TestDataFile("minimal_points_dataset.json"));
  const json robot = ReadJsonFile(TestDataFile("../../share/robots/ur5e.json"));
  WriteText(folder / "robots" / "my_ur.json", robot.dump());
  document["robot"] = "robots/my_ur.json";
  StatusOr<Dataset> from_file = LoadDataset(WriteText(folder / "file.json", document.dump()));
  ASSERT_TRUE(from_file.ok()) << from_file.message();
  EXPECT_EQ(from_file->robot.name, "ur5e");
  document["robot"] = robot;
  document["robot"]["name"] = "inline_ur";
  StatusOr<Dataset> inline_robot = LoadDataset(WriteText(folder / "inline.json", document.dump()));
  ASSERT_TRUE(inline_robot.ok()) << inline_robot.message();
  EXPECT_EQ(inline_robot->robot.name, "inline_ur");
  ASSERT_EQ(inline_robot->robot.NumJoints(), 6);
  EXPECT_EQ(inline_robot->robot.joints[1].a, -0.425);
}

TEST(DatasetLoad, ImageCaptureKeepsTheAbsoluteImagePath) {
  const std::filesystem::path folder = ScratchFolder();
  json document = ReadJsonFile(TestDataFile("minimal_points_dataset.json"));
  WriteText(folder / "images" / "0000.pgm", "P5 1 1 255\n\x80");
  document["target"]["plugin"] = "halcon_circles";
  json& capture = document["stations"][0]["captures"][0];
  capture.erase("points");
  capture["image"] = "images/0000.pgm";
  const StatusOr<Dataset> dataset = LoadDataset(WriteText(folder / "images.json", document.dump()));
  ASSERT_TRUE(dataset.ok()) << dataset.message();
  const Capture& loaded = dataset->stations[0].captures[0];
  EXPECT_EQ(loaded.source, ObservationSource::kImage);
  EXPECT_EQ(loaded.image_file, (folder / "images" / "0000.pgm").string());
  EXPECT_TRUE(loaded.points.empty());
}

// ---------------------------------------------------------------------------
// Errors: each bad dataset gives one line "<file>: <json.path>: expected ...".

class DatasetErrorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = ScratchFolder();
    minimal_ = ReadJsonFile(TestDataFile("minimal_points_dataset.json"));
  }

  json& Capture(int k) { return minimal_["stations"][0]["captures"][k]; }

  // Writes `document` as <name>, loads it and checks the error message.
  void ExpectError(const json& document, const std::string& json_path,
                   const std::string& expectation) {
    ExpectTextError(document.dump(2), json_path, expectation);
  }

  void ExpectTextError(const std::string& text, const std::string& json_path,
                       const std::string& expectation) {
    const std::string path = WriteText(folder_ / "bad_dataset.json", text);
    const StatusOr<Dataset> dataset = LoadDataset(path);
    ASSERT_FALSE(dataset.ok()) << "loaded although " << json_path << " is bad";
    const std::string& message = dataset.message();
    EXPECT_EQ(message.rfind(path + ": ", 0), 0u) << message;
    EXPECT_NE(message.find(": " + json_path + ": "), std::string::npos) << message;
    EXPECT_NE(message.find(expectation), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }

  std::filesystem::path folder_;
  json minimal_;
};

TEST_F(DatasetErrorTest, MissingField) {
  minimal_["sensor"].erase("plugin");
  ExpectError(minimal_, "sensor.plugin",
              "expected a non-empty string, got nothing (the field is missing)");
}

TEST_F(DatasetErrorTest, MissingSection) {
  minimal_.erase("stations");
  ExpectError(minimal_, "stations", "expected the section \"stations\", got nothing");
}

TEST_F(DatasetErrorTest, MissingRobotWithJointReadings) {
  minimal_.erase("robot");
  ExpectError(minimal_, "stations[0].captures[0].joints_deg",
              "expected a flange_pose, because the dataset has no \"robot\" section");
}

TEST_F(DatasetErrorTest, WrongType) {
  Capture(0)["joints_deg"] = "10, -100, -80, -90, 90, 0";
  ExpectError(minimal_, "stations[0].captures[0].joints_deg",
              "expected an array of 6 numbers (robot ur5e has 6 joints), got the string");
  minimal_ = ReadJsonFile(TestDataFile("minimal_points_dataset.json"));
  Capture(2)["points"][4][1] = "640";
  ExpectError(minimal_, "stations[0].captures[2].points[4][1]",
              "expected a number, got the string \"640\"");
  minimal_ = ReadJsonFile(TestDataFile("minimal_points_dataset.json"));
  minimal_["sensor"]["image_size_px"] = {1280.5, 1024};
  ExpectError(minimal_, "sensor.image_size_px[0]", "expected a positive integer, got the number");
}

TEST_F(DatasetErrorTest, UnknownKey) {
  Capture(1)["joint_deg"] = Capture(1)["joints_deg"];
  ExpectError(minimal_, "stations[0].captures[1].joint_deg", "got an unknown key");
  minimal_ = ReadJsonFile(TestDataFile("minimal_points_dataset.json"));
  minimal_["stations_"] = json::array();
  ExpectError(minimal_, "stations_", "expected one of the keys format, version");
}

TEST_F(DatasetErrorTest, WrongFormatOrVersion) {
  minimal_["version"] = 2;
  ExpectError(minimal_, "version", "expected the number 1 (this robocal reads dataset format");
  minimal_["version"] = 1;
  minimal_["format"] = "robocal";
  ExpectError(minimal_, "format", "expected the string \"robocal-dataset\"");
}

TEST_F(DatasetErrorTest, MissingReferencedFile) {
  Capture(1).erase("points");
  Capture(1)["image"] = "images/missing.png";
  minimal_["target"]["plugin"] = "halcon_circles";
  ExpectError(minimal_, "stations[0].captures[1].image",
              "expected an existing file, got \"images/missing.png\" (" +
                  (folder_ / "images/missing.png").string() + ": No such file");
  minimal_ = ReadJsonFile(TestDataFile("minimal_points_dataset.json"));
  minimal_["target"] = {{"plugin", "halcon_circles"}, {"definition", "plate.json"}};
  ExpectError(minimal_, "target.definition", "expected an existing file, got \"plate.json\"");
  minimal_["target"] = {{"control_points", {{0, 0, 0, 0}}}};
  minimal_["robot"] = "robots/mine.json";
  ExpectError(minimal_, "robot", "expected an existing file, got \"robots/mine.json\"");
}

TEST_F(DatasetErrorTest, UnknownRobotName) {
  minimal_["robot"] = "ur99";
  ExpectError(minimal_, "robot", "ur99");
}

TEST_F(DatasetErrorTest, BadInlineRobot) {
  minimal_["robot"] = {{"name", "r"}, {"joints", json::array()}};
  ExpectError(minimal_, "robot.joints", "got an empty array");
}

TEST_F(DatasetErrorTest, NonJsonFile) {
  ExpectTextError("{\n  \"format\": \"robocal-dataset\",\n  \"version\": 1,,\n}", "not valid JSON",
                  "line 3, column");
}

TEST_F(DatasetErrorTest, MissingDatasetFile) {
  const std::string path = (folder_ / "absent.json").string();
  const StatusOr<Dataset> dataset = LoadDataset(path);
  ASSERT_FALSE(dataset.ok());
  EXPECT_EQ(dataset.message(), path + ": cannot open: No such file or directory");
}

TEST_F(DatasetErrorTest, WrongJointCount) {
  Capture(2)["joints_deg"] = {1, 2, 3, 4, 5};
  ExpectError(minimal_, "stations[0].captures[2].joints_deg",
              "expected an array of 6 numbers (robot ur5e has 6 joints), got an array of 5 elements");
}

TEST_F(DatasetErrorTest, TwoObservationSourcesInOneCapture) {
  Capture(1)["cloud"] = "scan.ply";
  ExpectError(minimal_, "stations[0].captures[1]",
              "expected exactly one observation source (image, points or cloud), got points and "
              "cloud");
  Capture(1).erase("cloud");
  Capture(1).erase("points");
  ExpectError(minimal_, "stations[0].captures[1]", "observation source (image, points or cloud), got none");
}

TEST_F(DatasetErrorTest, TwoRobotPosesInOneCapture) {
  Capture(0)["joints"] = {0, 0, 0, 0, 0, 0};
  ExpectError(minimal_, "stations[0].captures[0]",
              "expected exactly one robot pose (joints_deg, joints or flange_pose), got joints_deg "
              "and joints");
}

TEST_F(DatasetErrorTest, MixedJointsAndFlangePose) {
  Capture(1).erase("joints_deg");
  Capture(1)["flange_pose"] = {{"tx", 0.5},       {"ty", 0},        {"tz", 0.5},
                               {"alpha_deg", 180}, {"beta_deg", 0}, {"gamma_deg", 0}};
  ExpectError(minimal_, "stations[0].captures[1].flange_pose",
              "expected joint readings (joints_deg or joints) like stations[0].captures[0] (all "
              "captures of a dataset must agree), got flange_pose");
}

TEST_F(DatasetErrorTest, IncompleteFlangePose) {
  json document = ReadJsonFile(TestDataFile("hand_eye_only_dataset.json"));
  document["stations"][0]["captures"][1]["flange_pose"].erase("gamma_deg");
  ExpectError(document, "stations[0].captures[1].flange_pose.gamma_deg", "expected a number");
}

TEST_F(DatasetErrorTest, DuplicatePointIdInCapture) {
  Capture(0)["points"][3][0] = 1;
  ExpectError(minimal_, "stations[0].captures[0].points[3][0]",
              "expected an id not used before in this capture (also at "
              "stations[0].captures[0].points[1]), got the number 1");
}

TEST_F(DatasetErrorTest, DuplicateControlPointId) {
  minimal_["target"]["control_points"][8][0] = 0;
  ExpectError(minimal_, "target.control_points[8][0]", "a control point id not used before");
}

TEST_F(DatasetErrorTest, PointIdThatIsNoControlPoint) {
  Capture(2)["points"][0][0] = 42;
  ExpectError(minimal_, "stations[0].captures[2].points[0][0]",
              "expected the id of a control point in target.control_points, got the number 42");
}

TEST_F(DatasetErrorTest, WeightsPerPoint) {
  Capture(0)["weights"] = {1, 1, 1};
  ExpectError(minimal_, "stations[0].captures[0].weights",
              "expected an array of 9 positive numbers (one per point), got an array of 3");
  Capture(0)["weights"] = {1, 1, 1, 1, 0, 1, 1, 1, 1};
  ExpectError(minimal_, "stations[0].captures[0].weights[4]", "expected a positive number");
}

TEST_F(DatasetErrorTest, CloudAndPixelsMixed) {
  WriteText(folder_ / "scan.ply", "ply\n");
  Capture(1).erase("points");
  Capture(1)["cloud"] = "scan.ply";
  ExpectError(minimal_, "stations[0].captures[1]",
              "expected an image or points like stations[0].captures[0]");
  WriteText(folder_ / "scan.xyz", "0 0 0\n");
  Capture(1)["cloud"] = "scan.xyz";
  ExpectError(minimal_, "stations[0].captures[1].cloud", "ending in .ply or .pcd");
}

TEST_F(DatasetErrorTest, CameraDescriptionNeededForPixels) {
  minimal_["sensor"].erase("image_size_px");
  ExpectError(minimal_, "sensor.image_size_px", "(the captures hold image observations)");
}

TEST_F(DatasetErrorTest, TargetWithoutPointsOrDefinition) {
  minimal_["target"] = {{"plugin", "halcon_circles"}};
  ExpectError(minimal_, "target.definition", "expected a target definition file");
}

TEST_F(DatasetErrorTest, EmptyStations) {
  minimal_["stations"] = json::array();
  ExpectError(minimal_, "stations", "expected a non-empty array of stations");
  minimal_["stations"] = {{{"name", "a"}, {"captures", json::array()}}};
  ExpectError(minimal_, "stations[0].captures", "expected a non-empty array of captures");
}

TEST_F(DatasetErrorTest, ParameterBothFixedAndFree) {
  minimal_["calibration"] = {{"fix", {"camera.sy", "joint1.theta"}}, {"free", {"camera.sy"}}};
  ExpectError(minimal_, "calibration.free[0]",
              "expected a parameter name that is not also in calibration.fix");
}

TEST_F(DatasetErrorTest, TopLevelNotAnObject) {
  ExpectTextError("[1, 2, 3]", "top level", "expected an object, got an array of 3 elements");
}

}  // namespace
}  // namespace robocal
