#include "robocal/robot_io.h"

#include <cstdio>
#include <fstream>

#include <gtest/gtest.h>

#include "kinematics_test_util.h"

namespace robocal {
namespace {

using kinematics_test::AllRobotNames;
using kinematics_test::RobotFile;

// Writes `text` to a file in the test's temporary folder; returns its path.
std::string WriteTemporary(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/robocal_robot_io_" + name;
  std::ofstream(path) << text;
  return path;
}

TEST(RobotIoTest, LoadsEveryShippedRobot) {
  for (const std::string& name : AllRobotNames()) {
    const StatusOr<RobotModel> robot = LoadRobotModel(RobotFile(name));
    ASSERT_TRUE(robot.ok()) << robot.message();
    EXPECT_EQ(robot->name, name);
    const bool track = name == "ur5e_on_linear_track";
    EXPECT_EQ(robot->NumJoints(), track ? 7 : 6);
    EXPECT_EQ(robot->NumRevolute(), 6);
    EXPECT_EQ(robot->NumPrismatic(), track ? 1 : 0);
  }
}

TEST(RobotIoTest, Ur5eHasTheManufacturersNominalDh) {
  const StatusOr<RobotModel> robot = LoadRobotModel(RobotFile("ur5e"));
  ASSERT_TRUE(robot.ok()) << robot.message();
  const double d[6] = {0.1625, 0, 0, 0.1333, 0.0997, 0.0996};
  const double a[6] = {0, -0.425, -0.3922, 0, 0, 0};
  const double alpha[6] = {M_PI / 2, 0, 0, M_PI / 2, -M_PI / 2, 0};
  for (size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(robot->joints[i].type, JointType::kRevolute);
    EXPECT_DOUBLE_EQ(robot->joints[i].d, d[i]);
    EXPECT_DOUBLE_EQ(robot->joints[i].a, a[i]);
    EXPECT_NEAR(robot->joints[i].alpha, alpha[i], 1e-15);
    EXPECT_EQ(robot->joints[i].theta, 0.0);
    EXPECT_EQ(robot->joints[i].beta, 0.0);
  }
}

TEST(RobotIoTest, LoadsByNameThroughTheShareFolder) {
  const StatusOr<RobotModel> robot = LoadRobotModelByName("ur10e");
  ASSERT_TRUE(robot.ok()) << robot.message();
  EXPECT_DOUBLE_EQ(robot->joints[1].a, -0.6127);
  const StatusOr<RobotModel> missing = LoadRobotModelByName("ur99");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.message().find("ur99"), std::string::npos) << missing.message();
  const StatusOr<RobotModel> path_like = LoadRobotModelByName("../robots/ur5e");
  ASSERT_FALSE(path_like.ok());
}

TEST(RobotIoTest, JsonRoundTrip) {
  for (const std::string& name : AllRobotNames()) {
    const StatusOr<RobotModel> robot = LoadRobotModel(RobotFile(name));
    ASSERT_TRUE(robot.ok());
    const StatusOr<RobotModel> back = RobotModelFromJsonText(RobotModelToJson(*robot), "text");
    ASSERT_TRUE(back.ok()) << back.message();
    EXPECT_EQ(back->name, robot->name);
    ASSERT_EQ(back->NumJoints(), robot->NumJoints());
    for (size_t i = 0; i < robot->joints.size(); ++i) {
      const NominalJoint& x = robot->joints[i];
      const NominalJoint& y = back->joints[i];
      EXPECT_EQ(x.type, y.type);
      EXPECT_EQ(x.d, y.d);
      EXPECT_EQ(x.a, y.a);
      EXPECT_NEAR(x.theta, y.theta, 1e-15);
      EXPECT_NEAR(x.alpha, y.alpha, 1e-15);
      EXPECT_NEAR(x.beta, y.beta, 1e-15);
    }
  }
}

TEST(RobotIoTest, AnglesMayBeGivenInRadians) {
  const StatusOr<RobotModel> robot = RobotModelFromJsonText(
      R"({"name": "r", "joints": [{"type": "revolute", "theta": 0.5, "d": 0.1, "a": 0.2,
          "alpha": -1.0}]})",
      "inline.json");
  ASSERT_TRUE(robot.ok()) << robot.message();
  EXPECT_EQ(robot->joints[0].theta, 0.5);
  EXPECT_EQ(robot->joints[0].alpha, -1.0);
  EXPECT_EQ(robot->joints[0].beta, 0.0);
}

// Each malformed file: the message names the file, the JSON path and the expectation.
TEST(RobotIoTest, MalformedFilesNameFileFieldAndExpectation) {
  const std::string good_joint =
      R"({"type": "revolute", "theta_deg": 0, "d": 0.1, "a": 0, "alpha_deg": 90})";
  struct Case {
    std::string name, text, path, expectation;
  };
  const std::vector<Case> cases = {
      {"not_json.json", "{\"name\": ", "", "not valid JSON"},
      // A number beyond double: nlohmann throws out_of_range, not parse_error
      // (it escaped LoadRobotModel; fuzz/corpus/robot/ replays it too).
      {"number_overflow.json",
       R"({"name": "r", "joints": [{"type": "revolute", "theta_deg": 0, "d": 1e400, "a": 0, "alpha_deg": 0}]})",
       "", "not valid JSON"},
      {"array.json", "[1, 2]", "top level", "expected a robot object"},
      {"no_name.json", "{\"joints\": [" + good_joint + "]}", "name", "expected a non-empty string"},
      {"no_joints.json", R"({"name": "r"})", "joints", "expected an array of 1 to 8 joint objects"},
      {"empty_joints.json", R"({"name": "r", "joints": []})", "joints", "got an empty array"},
      {"string_alpha.json",
       "{\"name\": \"r\", \"joints\": [" + good_joint + ", " + good_joint + "," +
           R"({"type": "revolute", "theta_deg": 0, "d": 0, "a": 0, "alpha_deg": "90"}]})",
       "joints[2].alpha_deg", "expected a number, got the string \"90\""},
      {"missing_d.json",
       R"({"name": "r", "joints": [{"type": "revolute", "theta_deg": 0, "a": 0, "alpha_deg": 0}]})",
       "joints[0].d", "expected a number, got nothing"},
      {"bad_type.json",
       R"({"name": "r", "joints": [{"type": "rotary", "theta_deg": 0, "d": 0, "a": 0, "alpha_deg": 0}]})",
       "joints[0].type", "expected \"revolute\" or \"prismatic\""},
      {"unknown_key.json",
       R"({"name": "r", "joints": [{"type": "revolute", "theta_deg": 0, "d": 0, "a": 0, "alpha_deg": 0, "lenght": 1}]})",
       "joints[0].lenght", "unknown key"},
      {"both_units.json",
       R"({"name": "r", "joints": [{"type": "revolute", "theta_deg": 0, "theta": 0, "d": 0, "a": 0, "alpha_deg": 0}]})",
       "joints[0].theta", "not both"},
  };
  for (const Case& c : cases) {
    const std::string path = WriteTemporary(c.name, c.text);
    const StatusOr<RobotModel> robot = LoadRobotModel(path);
    ASSERT_FALSE(robot.ok()) << c.name;
    const std::string& message = robot.message();
    EXPECT_EQ(message.rfind(path + ": ", 0), 0u) << message;
    if (!c.path.empty()) {
      EXPECT_NE(message.find(": " + c.path + ": "), std::string::npos) << message;
    }
    EXPECT_NE(message.find(c.expectation), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    std::remove(path.c_str());
  }
  const StatusOr<RobotModel> missing = LoadRobotModel("/nonexistent/robot.json");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.message().find("/nonexistent/robot.json: cannot open"), std::string::npos);
}

}  // namespace
}  // namespace robocal
