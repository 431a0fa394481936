// Exporters (robocal/interop.h, docs/interop.md), each read back by a parser
// of its own here and checked against robocal's geometry: the URDF and the UR
// kinematics YAML against the DHHM forward kinematics (eq. 5) over 50 random
// joint configurations to 1e-12 m / rad, the hand-eye against T_s_t^-1, the
// OpenCV camera (read with cv::FileStorage) against the camera plugin.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <random>
#include <regex>
#include <sstream>

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <tinyxml2.h>

#include "kinematics_test_util.h"
#include "plugin_test_util.h"
#include "robocal/interop.h"
#include "robocal/pinhole_sensor.h"
#include "robocal/kinematics.h"

namespace robocal {
namespace {

using kinematics_test::AllRobotNames;
using kinematics_test::LoadTestRobot;
using kinematics_test::RandomOffsets;
using kinematics_test::RandomReadings;

constexpr double kTolerance = 1e-12;  // m and rad
constexpr int kConfigurations = 50;

// Trans(xyz) Rz(y) Ry(p) Rx(r), written out from the URDF spec (fixed axes).
Rigid3d FromXyzRpy(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy) {
  const double cr = std::cos(rpy.x()), sr = std::sin(rpy.x());
  const double cp = std::cos(rpy.y()), sp = std::sin(rpy.y());
  const double cy = std::cos(rpy.z()), sy = std::sin(rpy.z());
  Eigen::Matrix3d rx, ry, rz;
  rx << 1, 0, 0, 0, cr, -sr, 0, sr, cr;
  ry << cp, 0, sp, 0, 1, 0, -sp, 0, cp;
  rz << cy, -sy, 0, sy, cy, 0, 0, 0, 1;
  return Rigid3d(rz * ry * rx, xyz);
}

Eigen::Vector3d ParseTriple(const std::string& text) {
  std::istringstream in(text);
  Eigen::Vector3d v;
  in >> v.x() >> v.y() >> v.z();
  EXPECT_FALSE(in.fail()) << text;
  return v;
}

// The largest differences ExpectNear has seen since the last PrintLargest.
double largest_m = 0.0, largest_rad = 0.0;

void ExpectNear(const Rigid3d& expected, const Rigid3d& actual, const std::string& label) {
  const double m = (expected.translation - actual.translation).norm();
  const double rad = RotationAngleBetween(expected.rotation, actual.rotation);
  largest_m = std::max(largest_m, m);
  largest_rad = std::max(largest_rad, rad);
  EXPECT_LT(m, kTolerance) << label;
  EXPECT_LT(rad, kTolerance) << label;
}

void PrintLargest(const std::string& what) {
  std::cout << what << ": largest difference " << largest_m << " m, " << largest_rad << " rad\n";
  largest_m = largest_rad = 0.0;
}

// A minimal URDF reader: the <joint> elements with their type, parent, child,
// origin and axis; enough for a serial chain.
struct UrdfJoint {
  std::string name, type, parent, child;
  Rigid3d origin;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();  // URDF default
};


std::string Attribute(const std::string& element, const std::string& name) {
  const std::regex pattern("\\b" + name + "=\"([^\"]*)\"");
  std::smatch match;
  return std::regex_search(element, match, pattern) ? match[1].str() : std::string();
}

std::map<std::string, UrdfJoint> ParseUrdfJoints(const std::string& xml) {
  std::map<std::string, UrdfJoint> joints;  // by child link
  const std::regex joint_pattern("<joint\\s([^>]*)>([\\s\\S]*?)</joint>");
  const std::regex tag_pattern("<(parent|child|origin|axis)\\s([^>]*)/>");
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), joint_pattern);
       it != std::sregex_iterator(); ++it) {
    UrdfJoint joint;
    joint.name = Attribute((*it)[1].str(), "name");
    joint.type = Attribute((*it)[1].str(), "type");
    const std::string body = (*it)[2].str();
    Eigen::Vector3d xyz = Eigen::Vector3d::Zero(), rpy = Eigen::Vector3d::Zero();
    for (auto tag = std::sregex_iterator(body.begin(), body.end(), tag_pattern);
         tag != std::sregex_iterator(); ++tag) {
      const std::string kind = (*tag)[1].str(), attributes = (*tag)[2].str();
      if (kind == "parent") joint.parent = Attribute(attributes, "link");
      if (kind == "child") joint.child = Attribute(attributes, "link");
      if (kind == "axis") joint.axis = ParseTriple(Attribute(attributes, "xyz"));
      if (kind == "origin") {
        if (!Attribute(attributes, "xyz").empty()) xyz = ParseTriple(Attribute(attributes, "xyz"));
        if (!Attribute(attributes, "rpy").empty()) rpy = ParseTriple(Attribute(attributes, "rpy"));
      }
    }
    joint.origin = FromXyzRpy(xyz, rpy);
    joints[joint.child] = joint;
  }
  return joints;
}

// T_root_link from the URDF: walk from `link` up to the root, each joint
// contributing origin * motion(q) (rotation about / translation along axis).
Rigid3d UrdfLinkPose(const std::map<std::string, UrdfJoint>& joints, const std::string& link,
                     const std::map<std::string, double>& values) {
  Rigid3d pose = Rigid3d::Identity();
  std::string current = link;
  for (int guard = 0; guard < 64; ++guard) {
    const auto it = joints.find(current);
    if (it == joints.end()) return pose;
    const UrdfJoint& joint = it->second;
    Rigid3d motion = Rigid3d::Identity();
    const double q = values.count(joint.name) ? values.at(joint.name) : 0.0;
    if (joint.type == "revolute" || joint.type == "continuous") {
      motion.rotation = Eigen::AngleAxisd(q, joint.axis.normalized()).toRotationMatrix();
    } else if (joint.type == "prismatic") {
      motion.translation = q * joint.axis.normalized();
    }
    pose = joint.origin * motion * pose;
    current = joint.parent;
  }
  ADD_FAILURE() << "URDF chain does not end";
  return pose;
}

SystemState StateOf(const RobotModel& robot, const std::vector<double>& offsets) {
  SystemState state;
  state.robot = robot;
  state.offsets = offsets;
  state.hand_eye << 0.05, 0.03, 0.1, 20 * M_PI / 180, 30 * M_PI / 180, 40 * M_PI / 180;
  return state;
}

TEST(ExportUrdf, ForwardKinematicsEqualsDhhmOverRandomConfigurations) {
  for (const std::string& name : AllRobotNames()) {
    SCOPED_TRACE(name);
    const RobotModel robot = LoadTestRobot(name);
    std::mt19937 rng(12);  // seed printed by the trace: 12
    // Offsets 20 x the paper's amplitudes, so that beta and every other
    // parameter is far from zero.
    const SystemState state = StateOf(robot, RandomOffsets(robot, rng, 20.0));
    const StatusOr<std::string> urdf = RobotUrdf(state, name);
    ASSERT_TRUE(urdf.ok()) << urdf.message();
    const auto joints = ParseUrdfJoints(*urdf);
    ASSERT_EQ(joints.size(), static_cast<size_t>(robot.NumJoints() + 2));
    int prismatic = 0;
    for (const auto& [child, joint] : joints) prismatic += joint.type == "prismatic";
    EXPECT_EQ(prismatic, robot.NumPrismatic());
    ExpectNear(state.T_s_t().Inverse(), joints.at("sensor").origin, "hand-eye joint");
    for (int trial = 0; trial < kConfigurations; ++trial) {
      const std::vector<double> q = RandomReadings(robot, rng);
      std::map<std::string, double> values;
      for (int i = 0; i < robot.NumJoints(); ++i) values["joint_" + std::to_string(i + 1)] = q[i];
      const Rigid3d T_b_t = ForwardKinematics(robot, q, state.offsets);
      ExpectNear(T_b_t, UrdfLinkPose(joints, "flange", values), "flange, trial " + std::to_string(trial));
      ExpectNear(T_b_t * state.T_s_t().Inverse(), UrdfLinkPose(joints, "sensor", values),
                 "sensor, trial " + std::to_string(trial));
    }
    PrintLargest(name + " URDF vs DHHM");
  }
}

// A hand-eye-only result (no robot): the sensor on the flange, read with
// tinyxml2 (the parser urdfdom uses), not with the regex reader above.
TEST(ExportUrdf, StateWithoutRobotGivesTheHandEyeAsAFixedJoint) {
  std::mt19937 rng(56);  // seed 56
  std::uniform_real_distribution<double> uniform(-M_PI, M_PI);
  for (int trial = 0; trial < 20; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    SystemState state;
    state.hand_eye << 0.1 * uniform(rng), 0.1 * uniform(rng), 0.1 * uniform(rng), uniform(rng),
        0.5 * uniform(rng), uniform(rng);
    const StatusOr<std::string> urdf = RobotUrdf(state, "", {"tool0", "camera_optical"});
    ASSERT_TRUE(urdf.ok()) << urdf.message();
    tinyxml2::XMLDocument document;
    ASSERT_EQ(document.Parse(urdf->c_str()), tinyxml2::XML_SUCCESS) << *urdf;
    const tinyxml2::XMLElement* robot = document.FirstChildElement("robot");
    ASSERT_NE(robot, nullptr);
    std::vector<std::string> links;
    for (auto* link = robot->FirstChildElement("link"); link; link = link->NextSiblingElement("link")) {
      links.push_back(link->Attribute("name"));
    }
    EXPECT_EQ(links, (std::vector<std::string>{"tool0", "camera_optical"}));
    const tinyxml2::XMLElement* joint = robot->FirstChildElement("joint");
    ASSERT_NE(joint, nullptr);
    EXPECT_EQ(joint->NextSiblingElement("joint"), nullptr);
    EXPECT_STREQ(joint->Attribute("name"), "hand_eye");
    EXPECT_STREQ(joint->Attribute("type"), "fixed");
    EXPECT_STREQ(joint->FirstChildElement("parent")->Attribute("link"), "tool0");
    EXPECT_STREQ(joint->FirstChildElement("child")->Attribute("link"), "camera_optical");
    const tinyxml2::XMLElement* origin = joint->FirstChildElement("origin");
    ASSERT_NE(origin, nullptr);
    ExpectNear(state.T_s_t().Inverse(),
               FromXyzRpy(ParseTriple(origin->Attribute("xyz")), ParseTriple(origin->Attribute("rpy"))),
               "hand-eye joint");
  }
  PrintLargest("robotless URDF vs T_s_t^-1");
}

TEST(ExportUrdf, FramesRenameFlangeAndSensorAndBadNamesAreRefused) {
  const SystemState state = StateOf(LoadTestRobot("ur5e"), {});
  const StatusOr<std::string> urdf = RobotUrdf(state, "ur5e", {"tool0", "camera_optical"});
  ASSERT_TRUE(urdf.ok()) << urdf.message();
  const auto joints = ParseUrdfJoints(*urdf);
  ASSERT_EQ(joints.count("tool0"), 1u);
  EXPECT_EQ(joints.at("tool0").parent, "link_6");
  ASSERT_EQ(joints.count("camera_optical"), 1u);
  EXPECT_EQ(joints.at("camera_optical").parent, "tool0");
  for (const ExportFrames& bad : {ExportFrames{"link_3", "sensor"}, ExportFrames{"flange", "base"},
                                  ExportFrames{"a b", "c"}, ExportFrames{"/tool0", "c"},
                                  ExportFrames{"x", "x"}, ExportFrames{"", "c"},
                                  ExportFrames{"t", "c\"/><evil"}}) {
    const StatusOr<std::string> refused = RobotUrdf(state, "ur5e", bad);
    EXPECT_FALSE(refused.ok()) << bad.parent << " " << bad.child;
  }
  EXPECT_TRUE(CheckFrameName("ur5e/tool0.camera-1_optical", "f").ok());
  const Status bad = CheckFrameName("-x", "--parent-frame");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.message().rfind("--parent-frame: expected a frame name", 0), 0u) << bad.message();
}

TEST(ExportUrdf, RefusesModelExtensions) {
  SystemState state = StateOf(LoadTestRobot("ur5e"), {});
  state.extensions["joint_elasticity"] = {1e-6};
  for (const StatusOr<std::string>& text : {RobotUrdf(state, "x"), UrKinematicsYaml(state)}) {
    ASSERT_FALSE(text.ok());
    EXPECT_NE(text.message().find("state.extensions: \"joint_elasticity\""), std::string::npos)
        << text.message();
  }
}

// The UR kinematics YAML: "  <frame>:" then "    <key>: <value>" lines.
std::map<std::string, std::map<std::string, double>> ParseUrYaml(const std::string& yaml,
                                                                 std::string* hash) {
  std::map<std::string, std::map<std::string, double>> frames;
  std::istringstream in(yaml);
  std::string line, frame;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const size_t colon = line.find(':');
    const size_t indent = line.find_first_not_of(' ');
    const std::string key = line.substr(indent, colon - indent);
    const std::string value = colon + 1 < line.size() ? line.substr(colon + 2) : "";
    if (indent == 2 && key == "hash") *hash = value;
    else if (indent == 2) frame = key;
    else if (indent == 4) frames[frame][key] = std::stod(value);
  }
  return frames;
}

TEST(ExportUrKinematics, ForwardKinematicsEqualsDhhmOverRandomConfigurations) {
  for (const char* name : {"ur3e", "ur5e", "ur10e", "ur16e"}) {
    SCOPED_TRACE(name);
    const RobotModel robot = LoadTestRobot(name);
    std::mt19937 rng(34);
    std::vector<double> offsets = RandomOffsets(robot, rng, 20.0);
    // The last joint's a, alpha, beta stay nominal (fixed by default,
    // docs/conventions.md): ur_description has no frame after wrist_3.
    for (int p : {kJointA, kJointAlpha, kJointBeta}) offsets[5 * kParametersPerJoint + p] = 0.0;
    const SystemState state = StateOf(robot, offsets);
    const StatusOr<std::string> yaml = UrKinematicsYaml(state);
    ASSERT_TRUE(yaml.ok()) << yaml.message();
    std::string hash;
    const auto frames = ParseUrYaml(*yaml, &hash);
    EXPECT_EQ(hash.rfind("calib_", 0), 0u) << hash;
    const char* names[6] = {"shoulder", "upper_arm", "forearm", "wrist_1", "wrist_2", "wrist_3"};
    for (int trial = 0; trial < kConfigurations; ++trial) {
      const std::vector<double> q = RandomReadings(robot, rng);
      Rigid3d T = Rigid3d::Identity();
      for (int i = 0; i < 6; ++i) {
        ASSERT_EQ(frames.count(names[i]), 1u) << names[i];
        const auto& f = frames.at(names[i]);
        T = T * FromXyzRpy({f.at("x"), f.at("y"), f.at("z")}, {f.at("roll"), f.at("pitch"), f.at("yaw")}) *
            Rigid3d(Eigen::AngleAxisd(q[i], Eigen::Vector3d::UnitZ()).toRotationMatrix(),
                    Eigen::Vector3d::Zero());
      }
      ExpectNear(ForwardKinematics(robot, q, offsets), T, "trial " + std::to_string(trial));
    }
    PrintLargest(std::string(name) + " UR kinematics vs DHHM");
  }
}

TEST(ExportUrKinematics, NominalUr5eMatchesThePublishedFrames) {
  const StatusOr<std::string> yaml = UrKinematicsYaml(StateOf(LoadTestRobot("ur5e"), {}));
  ASSERT_TRUE(yaml.ok()) << yaml.message();
  std::string hash;
  const auto frames = ParseUrYaml(*yaml, &hash);
  EXPECT_NEAR(frames.at("shoulder").at("z"), 0.1625, 1e-15);
  EXPECT_NEAR(frames.at("upper_arm").at("roll"), M_PI / 2, 1e-15);
  EXPECT_NEAR(frames.at("forearm").at("x"), -0.425, 1e-15);
  EXPECT_NEAR(frames.at("wrist_1").at("x"), -0.3922, 1e-15);
  EXPECT_NEAR(frames.at("wrist_1").at("z"), 0.1333, 1e-15);
  EXPECT_NEAR(frames.at("wrist_2").at("y"), -0.0997, 1e-15);
  EXPECT_NEAR(frames.at("wrist_3").at("y"), 0.0996, 1e-15);
}

TEST(ExportUrKinematics, RefusesARestAfterTheLastJointAndOtherRobots) {
  const RobotModel robot = LoadTestRobot("ur5e");
  std::vector<double> offsets(kParametersPerJoint * 6, 0.0);
  offsets[5 * kParametersPerJoint + kJointA] = 1e-4;
  const StatusOr<std::string> yaml = UrKinematicsYaml(StateOf(robot, offsets));
  ASSERT_FALSE(yaml.ok());
  EXPECT_NE(yaml.message().find("joint6"), std::string::npos) << yaml.message();
  const StatusOr<std::string> track =
      UrKinematicsYaml(StateOf(LoadTestRobot("ur5e_on_linear_track"), {}));
  ASSERT_FALSE(track.ok());
  EXPECT_NE(track.message().find("6 revolute"), std::string::npos) << track.message();
}

std::vector<double> YamlList(const std::string& yaml, const std::string& key) {
  const std::regex pattern(key + ": \\[([^\\]]*)\\]");
  std::smatch match;
  std::vector<double> values;
  if (!std::regex_search(yaml, match, pattern)) {
    ADD_FAILURE() << "no " << key;
    return values;
  }
  std::string text = match[1].str();
  for (char& c : text) c = c == ',' ? ' ' : c;
  std::istringstream in(text);
  for (double v; in >> v;) values.push_back(v);
  return values;
}

TEST(ExportHandEye, TranslationQuaternionAndMatrixAreTheInverseHandEye) {
  SystemState state;
  state.hand_eye << -0.09e-3, 75.99e-3, -128.916e-3, 0.189 * M_PI / 180, 0.432 * M_PI / 180,
      225.102 * M_PI / 180;
  const std::string yaml = HandEyeYaml(state);
  const Rigid3d T_t_s = state.T_s_t().Inverse();
  const std::vector<double> t = YamlList(yaml, "translation_m");
  const std::vector<double> q = YamlList(yaml, "quaternion_xyzw");
  ASSERT_EQ(t.size(), 3u);
  ASSERT_EQ(q.size(), 4u);
  const Eigen::Quaterniond quaternion(q[3], q[0], q[1], q[2]);
  EXPECT_NEAR(quaternion.norm(), 1.0, 1e-15);
  ExpectNear(T_t_s, Rigid3d(quaternion.toRotationMatrix(), {t[0], t[1], t[2]}), "quaternion");
  // static_transform_publisher order, and the 4 x 4 rows.
  std::smatch match;
  ASSERT_TRUE(std::regex_search(yaml, match, std::regex("static_transform_publisher: \"([^\"]*)\"")));
  std::istringstream in(match[1].str());
  for (int i = 0; i < 7; ++i) {
    double v = 0;
    in >> v;
    EXPECT_EQ(v, i < 3 ? t[i] : q[i - 3]) << i;
  }
  Eigen::Matrix4d m;
  std::istringstream rows(yaml.substr(yaml.find("matrix:")));
  std::string line;
  std::getline(rows, line);
  for (int r = 0; r < 4; ++r) {
    std::getline(rows, line);
    const std::vector<double> row = YamlList("x: " + line.substr(line.find('[')), "x");
    ASSERT_EQ(row.size(), 4u);
    for (int c = 0; c < 4; ++c) m(r, c) = row[c];
  }
  ExpectNear(T_t_s, Rigid3d(m.topLeftCorner<3, 3>(), m.topRightCorner<3, 1>()), "matrix");
  EXPECT_EQ(m.row(3), Eigen::RowVector4d(0, 0, 0, 1));
}

// The words of `ros2 run tf2_ros static_transform_publisher --x .. --child-frame-id C`.
std::map<std::string, std::string> Ros2Options(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> words;
  for (std::string word; in >> word;) words.push_back(word);
  EXPECT_EQ(words.size(), 22u) << line;
  std::map<std::string, std::string> options;
  if (words.size() < 4) return options;
  EXPECT_EQ(words[0] + " " + words[1] + " " + words[2] + " " + words[3],
            "ros2 run tf2_ros static_transform_publisher");
  for (size_t i = 4; i + 1 < words.size(); i += 2) options[words[i]] = words[i + 1];
  return options;
}

// The tf YAML read with yaml-cpp (not the writer's text code), and its ROS 2
// command line, against the transform.
void ExpectTransformYaml(const std::string& yaml, const Rigid3d& expected,
                         const ExportFrames& frames) {
  const YAML::Node root = YAML::Load(yaml);
  EXPECT_EQ(root["parent_frame"].as<std::string>(), frames.parent);
  EXPECT_EQ(root["child_frame"].as<std::string>(), frames.child);
  const auto t = root["translation_m"].as<std::vector<double>>();
  const auto q = root["quaternion_xyzw"].as<std::vector<double>>();
  ASSERT_EQ(t.size(), 3u);
  ASSERT_EQ(q.size(), 4u);
  EXPECT_GE(q[3], 0.0);
  const Eigen::Quaterniond quaternion(q[3], q[0], q[1], q[2]);
  EXPECT_NEAR(quaternion.norm(), 1.0, 1e-15);
  ExpectNear(expected, Rigid3d(quaternion.toRotationMatrix(), {t[0], t[1], t[2]}), "yaml");
  const std::string command = root["ros2_static_transform_publisher"].as<std::string>();
  EXPECT_EQ(command, Ros2StaticTransformCommand(expected, frames));
  auto o = Ros2Options(command);
  ASSERT_EQ(o.size(), 9u) << command;
  EXPECT_EQ(o["--frame-id"], frames.parent);
  EXPECT_EQ(o["--child-frame-id"], frames.child);
  const Eigen::Quaterniond from_command(std::stod(o["--qw"]), std::stod(o["--qx"]),
                                        std::stod(o["--qy"]), std::stod(o["--qz"]));
  ExpectNear(expected,
             Rigid3d(from_command.normalized().toRotationMatrix(),
                     {std::stod(o["--x"]), std::stod(o["--y"]), std::stod(o["--z"])}),
             "ros2 command");
}

TEST(ExportHandEye, FramesAndTheRos2CommandReadBackWithYamlCpp) {
  std::mt19937 rng(78);  // seed 78
  std::uniform_real_distribution<double> uniform(-M_PI, M_PI);
  for (int trial = 0; trial < 20; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    SystemState state;  // no robot: a hand-eye-only result
    state.hand_eye << 0.1 * uniform(rng), 0.1 * uniform(rng), 0.1 * uniform(rng), uniform(rng),
        0.5 * uniform(rng), uniform(rng);
    state.world_base.push_back(state.hand_eye.reverse());
    state.world_base.push_back(-state.hand_eye);
    ExpectTransformYaml(HandEyeYaml(state), state.T_s_t().Inverse(), {"flange", "sensor"});
    ExpectTransformYaml(HandEyeYaml(state, {"tool0", "camera_optical"}), state.T_s_t().Inverse(),
                        {"tool0", "camera_optical"});
    for (int station = 0; station < 2; ++station) {
      const StatusOr<std::string> yaml = WorldBaseYaml(state, station, {"base_link", "grid"});
      ASSERT_TRUE(yaml.ok()) << yaml.message();
      ExpectTransformYaml(*yaml, state.T_b_w(station), {"base_link", "grid"});
      EXPECT_EQ(YAML::Load(*yaml)["station"].as<int>(), station);
    }
  }
  PrintLargest("hand-eye / world-base YAML and ROS 2 command");
  SystemState state;
  state.world_base.resize(1);
  const StatusOr<std::string> missing = WorldBaseYaml(state, 1);
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.message().find("state.world_base: expected a station in 0..0, got 1"),
            std::string::npos)
      << missing.message();
}

TEST(ExportUrKinematics, RefusesAHandEyeOnlyResultWithAdvice) {
  const StatusOr<std::string> yaml = UrKinematicsYaml(SystemState());
  ASSERT_FALSE(yaml.ok());
  EXPECT_NE(yaml.message().find("hand-eye-only result has no kinematics"), std::string::npos)
      << yaml.message();
}

// The camera of `names` / `values` as a SystemState and as the built plugin.
struct CameraCase {
  std::string name, distortion;
  int width, height;
  std::vector<double> intrinsics;
};

// The camera plugin's sensor for a case.
std::unique_ptr<ProjectiveSensor> CaseSensor(const CameraCase& camera) {
  std::string error;
  std::unique_ptr<ProjectiveSensor> sensor = testing::CreateBuiltSensor(
      "camera",
      R"({"plugin": "camera", "distortion": ")" + camera.distortion + R"(", "image_size_px": [)" +
          std::to_string(camera.width) + ", " + std::to_string(camera.height) + "]}",
      &error);
  EXPECT_NE(sensor, nullptr) << error;
  return sensor;
}

// FitOpenCvCamera on the case's camera, through the plugin's projection.
StatusOr<OpenCvCamera> FitCase(const CameraCase& camera) {
  const std::unique_ptr<ProjectiveSensor> sensor = CaseSensor(camera);
  if (sensor == nullptr) return Status::Error("no camera plugin");
  return FitOpenCvCamera(*sensor, camera.intrinsics, camera.width, camera.height);
}

// OpenCV's camera read back with cv::FileStorage.
OpenCvCamera ReadWithFileStorage(const std::string& yaml) {
  cv::FileStorage storage(yaml, cv::FileStorage::READ | cv::FileStorage::MEMORY);
  EXPECT_TRUE(storage.isOpened());
  cv::Mat k, d;
  storage["camera_matrix"] >> k;
  storage["distortion_coefficients"] >> d;
  OpenCvCamera camera;
  EXPECT_EQ(k.rows, 3);
  EXPECT_EQ(d.total(), 5u);
  camera.fx = k.at<double>(0, 0), camera.fy = k.at<double>(1, 1);
  camera.cx = k.at<double>(0, 2), camera.cy = k.at<double>(1, 2);
  camera.k1 = d.at<double>(0), camera.k2 = d.at<double>(1), camera.p1 = d.at<double>(2);
  camera.p2 = d.at<double>(3), camera.k3 = d.at<double>(4);
  camera.image_width = static_cast<int>(storage["image_width"]);
  camera.image_height = static_cast<int>(storage["image_height"]);
  camera.max_error_px = static_cast<double>(storage["fit_max_error_px"]);
  return camera;
}

// The largest |OpenCV - robocal| pixel over rays through a grid of pixels
// (the plugin's Unproject, then both projections), and a check of
// OpenCvProject against cv::projectPoints on the same points.
double LargestPixelError(const CameraCase& camera, const OpenCvCamera& opencv) {
  const std::unique_ptr<ProjectiveSensor> sensor = CaseSensor(camera);
  if (sensor == nullptr) return 1e9;
  double largest = 0.0;
  std::vector<cv::Point3d> points;
  std::vector<Eigen::Vector2d> ours;
  for (double row = 3.5; row < camera.height; row += 37.0) {
    for (double col = 1.25; col < camera.width; col += 41.0) {
      Eigen::Vector3d ray;
      if (!sensor->Unproject(camera.intrinsics.data(), {col, row}, &ray)) continue;
      const Eigen::Vector3d p_s = 0.7 * ray;
      Eigen::Vector2d pixel;
      EXPECT_TRUE(sensor->Project(camera.intrinsics.data(), p_s, &pixel, nullptr, nullptr));
      EXPECT_LT((pixel - Eigen::Vector2d(col, row)).norm(), 1e-6);
      const Eigen::Vector2d theirs = OpenCvProject(opencv, p_s);
      largest = std::max(largest, (theirs - pixel).norm());
      points.emplace_back(p_s.x(), p_s.y(), p_s.z());
      ours.push_back(theirs);
    }
  }
  const cv::Matx33d k(opencv.fx, 0, opencv.cx, 0, opencv.fy, opencv.cy, 0, 0, 1);
  const std::vector<double> d = {opencv.k1, opencv.k2, opencv.p1, opencv.p2, opencv.k3};
  std::vector<cv::Point2d> projected;
  cv::projectPoints(points, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), k, d, projected);
  for (size_t i = 0; i < projected.size(); ++i) {
    EXPECT_LT(std::hypot(projected[i].x - ours[i].x(), projected[i].y - ours[i].y()), 1e-9);
  }
  return largest;
}

TEST(ExportCamera, WithoutDistortionTheConversionIsExact) {
  for (const CameraCase& camera :
       {CameraCase{"pinhole_division", "division", 1280, 1024, {8e-3, 0, 5.2e-6, 5.25e-6, 640.5, 511}},
        CameraCase{"pinhole_polynomial", "polynomial", 1280, 1024,
                   {8e-3, 0, 0, 0, 0, 0, 5.2e-6, 5.25e-6, 640.5, 511}}}) {
    SCOPED_TRACE(camera.name);
    const StatusOr<OpenCvCamera> fitted = FitCase(camera);
    ASSERT_TRUE(fitted.ok()) << fitted.message();
    const OpenCvCamera read = ReadWithFileStorage(OpenCvCameraYaml(*fitted));
    EXPECT_DOUBLE_EQ(read.fx, 8e-3 / 5.2e-6);
    EXPECT_DOUBLE_EQ(read.fy, 8e-3 / 5.25e-6);
    EXPECT_LT(fitted->max_error_px, 1e-9);
    EXPECT_LT(LargestPixelError(camera, read), 1e-9);
  }
}

// HALCON's models map distorted -> undistorted, OpenCV's undistorted ->
// distorted: they are not the same family, so the conversion is a fit. The
// error the file states bounds what an independent check finds.
TEST(ExportCamera, DistortedModelsAreFittedAndTheStoredErrorIsHonest) {
  for (const CameraCase& camera :
       {CameraCase{"paper_division", "division", 1280, 1024, {8.43e-3, 2000.0, 5.21e-6, 5.2e-6, 645.0, 502.0}},
        CameraCase{"real_ids_polynomial", "polynomial", 2448, 2440,
                   {12.123e-3, 661.24, -5.063e6, 112.398e9, 13.198e-3, -21.494e-3, 3.45e-6,
                    3.45e-6, 1214.214, 1020.814}}}) {
    SCOPED_TRACE(camera.name);
    const StatusOr<OpenCvCamera> fitted = FitCase(camera);
    ASSERT_TRUE(fitted.ok()) << fitted.message();
    const OpenCvCamera read = ReadWithFileStorage(OpenCvCameraYaml(*fitted));
    EXPECT_EQ(read.max_error_px, fitted->max_error_px);
    const double largest = LargestPixelError(camera, read);
    std::cout << camera.name << ": fit max " << fitted->max_error_px << " px, rms "
              << fitted->rms_error_px << " px; independent check max " << largest << " px\n";
    EXPECT_LE(largest, 1.05 * fitted->max_error_px + 1e-9);
    EXPECT_LT(fitted->max_error_px, 1.0);  // a usable fit for these lenses
    const std::string ros = RosCameraInfoYaml(*fitted, "cam");
    const std::vector<double> d = YamlList(ros, "distortion_coefficients:\n  rows: 1\n  cols: 5\n  data");
    ASSERT_EQ(d.size(), 5u);
    EXPECT_EQ(d[0], read.k1);
    EXPECT_EQ(d[4], read.k3);
    EXPECT_NE(ros.find("distortion_model: plumb_bob"), std::string::npos);
  }
}

TEST(ExportCamera, ErrorsNameTheField) {
  const CameraCase camera{"pinhole", "division", 1280, 1024, {8e-3, 0, 5.2e-6, 5.25e-6, 640.5, 511}};
  const std::unique_ptr<ProjectiveSensor> sensor = CaseSensor(camera);
  ASSERT_NE(sensor, nullptr);
  const std::vector<double> too_few(camera.intrinsics.begin(), camera.intrinsics.end() - 1);
  EXPECT_NE(FitOpenCvCamera(*sensor, too_few, 10, 10).message().find("state.intrinsics"),
            std::string::npos);
  EXPECT_NE(FitOpenCvCamera(*sensor, camera.intrinsics, 0, 10).message().find("image_width"),
            std::string::npos);
  std::vector<double> no_focal_length = camera.intrinsics;
  no_focal_length[0] = 0.0;
  EXPECT_NE(FitOpenCvCamera(*sensor, no_focal_length, 10, 10).message().find("optical axis"),
            std::string::npos);
}

// The fit reads the model only through the sensor's Project / Unproject: a
// sensor that is not the camera plugin (a pinhole in pixel units) is fitted
// exactly.
TEST(ExportCamera, AnyProjectiveSensorIsFittedThroughItsProjection) {
  const PinholeSensor pinhole(640, 480);
  const StatusOr<OpenCvCamera> fitted = FitOpenCvCamera(pinhole, {500.0, 320.5, 239.0}, 640, 480);
  ASSERT_TRUE(fitted.ok()) << fitted.message();
  EXPECT_DOUBLE_EQ(fitted->fx, 500.0);
  EXPECT_DOUBLE_EQ(fitted->fy, 500.0);
  EXPECT_DOUBLE_EQ(fitted->cx, 320.5);
  EXPECT_DOUBLE_EQ(fitted->cy, 239.0);
  EXPECT_LT(std::abs(fitted->k1) + std::abs(fitted->k2) + std::abs(fitted->k3), 1e-12);
  EXPECT_EQ(fitted->source_model, "pinhole");
  EXPECT_LT(fitted->max_error_px, 1e-9);
}

// Issue 25, item 5: a name goes into the URDF and the camera_info YAML
// escaped, so that any name gives well-formed files that read back to it
// (before, `--name 'a"<b'` wrote XML no parser accepts, and a name with ": "
// or a newline made YAML keys of its own).
TEST(ExportNames, AreEscapedInUrdfAndYaml) {
  const std::string name = "arm \"A\" <1> & 'b': x\n# c\\";
  const RobotModel robot = LoadTestRobot("ur5e");
  std::mt19937 rng(3);
  const StatusOr<std::string> urdf = RobotUrdf(StateOf(robot, RandomOffsets(robot, rng, 1.0)), name);
  ASSERT_TRUE(urdf.ok()) << urdf.message();
  const size_t open = urdf->find("<robot name=\"");
  ASSERT_NE(open, std::string::npos);
  const size_t begin = open + 13, end = urdf->find('"', begin);
  ASSERT_NE(end, std::string::npos);
  std::string attribute = urdf->substr(begin, end - begin);
  EXPECT_EQ(attribute.find('<'), std::string::npos) << attribute;
  EXPECT_EQ(urdf->substr(end, 3), "\">\n");
  for (const auto& [entity, text] : std::vector<std::pair<std::string, std::string>>{
           {"&lt;", "<"}, {"&gt;", ">"}, {"&quot;", "\""}, {"&apos;", "'"}, {"&amp;", "&"}}) {
    for (size_t at = attribute.find(entity); at != std::string::npos; at = attribute.find(entity, at + 1)) {
      attribute.replace(at, entity.size(), text);
    }
  }
  EXPECT_EQ(attribute, "arm \"A\" <1> & 'b': x?# c\\");  // the newline, not allowed in XML 1.0: '?'
  const CameraCase camera{"pinhole", "division", 1280, 1024, {8e-3, 0, 5.2e-6, 5.25e-6, 640.5, 511}};
  const StatusOr<OpenCvCamera> fitted = FitCase(camera);
  ASSERT_TRUE(fitted.ok()) << fitted.message();
  const YAML::Node ros = YAML::Load(RosCameraInfoYaml(*fitted, name));
  EXPECT_EQ(ros["camera_name"].as<std::string>(), name);
  EXPECT_EQ(ros["image_width"].as<int>(), 1280);
}

// Issue 25, item 5: a focal length of 1e308 m gave fx = inf, exported as
// "inf" into camera_matrix; now the fit is refused naming the value.
TEST(ExportCamera, RefusesNonFiniteFittedValues) {
  const CameraCase camera{"huge_c", "division", 1280, 1024, {1e308, 0, 5.2e-6, 5.25e-6, 640.5, 511}};
  const StatusOr<OpenCvCamera> fitted = FitCase(camera);
  ASSERT_FALSE(fitted.ok());
  EXPECT_NE(fitted.message().find("camera_matrix fx is inf"), std::string::npos) << fitted.message();
  EXPECT_NE(fitted.message().find("expected finite"), std::string::npos) << fitted.message();
}

}  // namespace
}  // namespace robocal
