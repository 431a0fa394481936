// Robots from URDF (urdf_robot.h, dhhm_conversion.h; docs/kinematics.md
// "Robots from URDF"): every URDF of share/robots/ read by urdfdom (an
// independent reader) and its forward kinematics compared with the converted
// DHHM model; the parameter selection of the converted URs against the
// paper's; random chains; the errors.
#include "robocal/urdf_robot.h"

#include <filesystem>
#include <map>
#include <random>
#include <set>

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <urdf_parser/urdf_parser.h>

#include "kinematics_test_util.h"
#include "robocal/dhhm_conversion.h"
#include "robocal/file_io.h"
#include "robocal/joint_coupling.h"
#include "robocal/kinematics.h"
#include "robocal/parameter_selection.h"
#include "robocal/robot_io.h"
#include "test_paths.h"

namespace robocal {
namespace {

std::string ShareRobots() { return std::string(test_paths::DataDir()) + "/../../share/robots"; }

std::vector<std::string> ShippedUrdfs() {
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(ShareRobots())) {
    if (entry.path().extension() == ".urdf") files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

Rigid3d FromUrdfdom(const urdf::Pose& pose) {
  const Eigen::Quaterniond q(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
  return Rigid3d(q.normalized().toRotationMatrix(),
                 Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z));
}

// The URDF's forward kinematics root -> tip by urdfdom's parse: each child
// link = parent * origin * (rotation about / slide along the axis by q).
struct UrdfdomChain {
  std::vector<urdf::JointConstSharedPtr> joints;  // root first, fixed ones included
  int moving = 0;

  Rigid3d Forward(const std::vector<double>& q) const {
    Rigid3d T = Rigid3d::Identity();
    size_t k = 0;
    for (const urdf::JointConstSharedPtr& joint : joints) {
      T = T * FromUrdfdom(joint->parent_to_joint_origin_transform);
      if (joint->type == urdf::Joint::FIXED) continue;
      const Eigen::Vector3d axis(joint->axis.x, joint->axis.y, joint->axis.z);
      if (joint->type == urdf::Joint::PRISMATIC) {
        T = T * Rigid3d(Eigen::Matrix3d::Identity(), q[k] * axis);
      } else {
        T = T * Rigid3d(Eigen::AngleAxisd(q[k], axis.normalized()).toRotationMatrix(),
                        Eigen::Vector3d::Zero());
      }
      ++k;
    }
    return T;
  }
};

UrdfdomChain ReadWithUrdfdom(const std::string& path, const std::string& tip) {
  const StatusOr<std::string> text = ReadTextFile(path);
  EXPECT_TRUE(text.ok());
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(*text);
  UrdfdomChain chain;
  if (!model) {
    ADD_FAILURE() << "urdfdom cannot parse " << path;
    return chain;
  }
  urdf::LinkConstSharedPtr link = model->getLink(tip);
  while (link && link->parent_joint) {
    chain.joints.insert(chain.joints.begin(), link->parent_joint);
    if (link->parent_joint->type != urdf::Joint::FIXED) ++chain.moving;
    link = model->getLink(link->parent_joint->parent_link_name);
  }
  return chain;
}

std::vector<double> RandomReadingsWithin(const RobotModel& robot, std::mt19937& rng) {
  std::vector<double> q;
  for (const NominalJoint& joint : robot.joints) {
    std::pair<double, double> limits = JointLimits(joint);
    if (!std::isfinite(limits.first)) limits = {-0.5, 0.5};
    q.push_back(std::uniform_real_distribution<double>(limits.first, limits.second)(rng));
  }
  return q;
}

double RotationError(const Rigid3d& a, const Rigid3d& b) {
  return Eigen::AngleAxisd(a.rotation.transpose() * b.rotation).angle();
}

TEST(UrdfRobotTest, ShipsTheUrsA7AxisArmAnIndustrialArmAndAScara) {
  std::set<std::string> names;
  for (const std::string& file : ShippedUrdfs()) names.insert(std::filesystem::path(file).stem());
  for (const char* expected : {"ur3e", "ur5e", "ur10e", "ur16e", "franka_panda", "kuka_iiwa14",
                               "abb_irb120", "scara_rrpr"}) {
    EXPECT_EQ(names.count(expected), 1u) << expected;
  }
}

// The acceptance figure of issue 22: |t_urdf - t_dhhm| and the rotation angle
// between them below 1e-12 over 100 random configurations, every shipped URDF.
TEST(UrdfRobotTest, ForwardKinematicsOfEveryShippedUrdfEqualsTheConvertedModel) {
  const unsigned seed = 20261224u;
  std::mt19937 rng(seed);
  for (const std::string& file : ShippedUrdfs()) {
    const StatusOr<SerialChain> chain = SerialChainFromUrdfText(*ReadTextFile(file), file);
    ASSERT_TRUE(chain.ok()) << chain.message();
    const StatusOr<RobotModel> robot = LoadRobotModel(file);
    ASSERT_TRUE(robot.ok()) << robot.message();
    const UrdfdomChain reference = ReadWithUrdfdom(file, chain->tip_link);
    ASSERT_EQ(reference.moving, robot->NumJoints()) << file;
    double worst_translation = 0.0, worst_rotation = 0.0;
    for (int trial = 0; trial < 100; ++trial) {
      const std::vector<double> q = RandomReadingsWithin(*robot, rng);
      const Rigid3d urdf = reference.Forward(q);
      const Rigid3d dhhm = ForwardKinematics(*robot, q);
      worst_translation = std::max(worst_translation, (urdf.translation - dhhm.translation).norm());
      worst_rotation = std::max(worst_rotation, RotationError(urdf, dhhm));
      // The reader's own chain (fixed joints folded) agrees as well.
      EXPECT_LT((ChainForwardKinematics(*chain, q).translation - urdf.translation).norm(), 1e-12);
    }
    std::printf("%s: %d joints, max |dt| = %.2e m, max rotation %.2e rad (seed %u)\n",
                std::filesystem::path(file).filename().c_str(), robot->NumJoints(), worst_translation,
                worst_rotation, seed);
    EXPECT_LT(worst_translation, 1e-12) << file;
    EXPECT_LT(worst_rotation, 1e-12) << file;
  }
}

// The UR URDFs are the DH tables of robots/*.json: the same base and flange
// frames, so the converted model has the same forward kinematics.
TEST(UrdfRobotTest, UrUrdfsHaveTheForwardKinematicsOfTheRobotFiles) {
  std::mt19937 rng(7);
  for (const char* name : {"ur3e", "ur5e", "ur10e", "ur16e"}) {
    const RobotModel json = kinematics_test::LoadTestRobot(name);
    const StatusOr<RobotModel> urdf = LoadRobotModel(ShareRobots() + "/" + name + ".urdf");
    ASSERT_TRUE(urdf.ok()) << urdf.message();
    EXPECT_EQ(urdf->name, name);
    for (int trial = 0; trial < 20; ++trial) {
      const std::vector<double> q = kinematics_test::RandomReadings(json, rng);
      EXPECT_LT((ForwardKinematics(json, q).translation - ForwardKinematics(*urdf, q).translation).norm(),
                1e-12)
          << name;
    }
  }
}

std::set<std::string> EstimatedNames(const std::vector<bool>& estimated) {
  std::set<std::string> names;
  for (size_t i = 0; i < estimated.size(); ++i) {
    if (estimated[i]) names.insert(OffsetName(static_cast<int>(i)));
  }
  return names;
}

// Issue 22: on every UR the selection of the converted URDF is the paper's.
TEST(UrdfRobotTest, SelectionOnEveryUrUrdfIsThePapers) {
  const std::set<std::string> paper = {
      "joint1.a", "joint1.alpha", "joint2.theta", "joint2.a", "joint2.alpha", "joint2.beta",
      "joint3.theta", "joint3.a", "joint3.alpha", "joint3.beta", "joint4.theta", "joint4.d",
      "joint4.a", "joint4.alpha", "joint5.theta", "joint5.d", "joint5.a", "joint5.alpha"};
  for (const char* name : {"ur3e", "ur5e", "ur10e", "ur16e"}) {
    const StatusOr<RobotModel> robot = LoadRobotModel(ShareRobots() + "/" + name + ".urdf");
    ASSERT_TRUE(robot.ok()) << robot.message();
    const ParameterSelection selection = SelectEstimatedOffsets(*robot);
    EXPECT_TRUE(selection.by_rules) << name;
    EXPECT_TRUE(selection.dropped.empty()) << name;
    EXPECT_EQ(EstimatedNames(selection.estimated), paper) << name;
    EXPECT_EQ(selection.estimated, DefaultEstimatedOffsets(kinematics_test::LoadTestRobot(name))) << name;
  }
}

// Every shipped URDF: the estimated set has full rank with the poses
// (minimal) and all offsets add no rank (complete); where the poses are
// determined (all but the SCARA) 12 + #estimated = 4r + 2p + 6.
TEST(UrdfRobotTest, SelectionIsMinimalAndCompleteForEveryShippedUrdf) {
  for (const std::string& file : ShippedUrdfs()) {
    const StatusOr<RobotModel> robot = LoadRobotModel(file);
    ASSERT_TRUE(robot.ok()) << robot.message();
    const ParameterSelection selection = SelectEstimatedOffsets(*robot);
    const int count = CountEstimated(selection.estimated);
    std::printf("%s\n", ParameterSelectionReport(*robot, selection).c_str());
    const std::vector<bool> none(selection.estimated.size(), false), all(selection.estimated.size(), true);
    EXPECT_EQ(PoseJacobianRank(*robot, none), selection.pose_rank) << file;
    EXPECT_EQ(PoseJacobianRank(*robot, selection.estimated), selection.pose_rank + count) << file;
    EXPECT_EQ(PoseJacobianRank(*robot, all), selection.pose_rank + count) << file;
    EXPECT_EQ(count, selection.minimal_count) << file;
    if (selection.pose_rank == 12) {
      EXPECT_EQ(12 + count, MinimalParameterCount(*robot)) << file;
    }
  }
}

// Revolute 7-axis arms: the paper's rules give a minimal set (4 * 7 + 6 - 12 = 22).
TEST(UrdfRobotTest, SevenAxisArmsFollowThePapersRules) {
  for (const char* name : {"franka_panda", "kuka_iiwa14"}) {
    const StatusOr<RobotModel> robot = LoadRobotModelByName(name);
    ASSERT_TRUE(robot.ok()) << robot.message();
    EXPECT_EQ(robot->NumJoints(), 7);
    const ParameterSelection selection = SelectEstimatedOffsets(*robot);
    EXPECT_TRUE(selection.by_rules) << name;
    EXPECT_EQ(CountEstimated(selection.estimated), 22) << name;
  }
}

// The SCARA: all axes parallel, one slide. The poses have rank 11 (tz of the
// hand-eye and of the world-base side together), 9 offsets are identifiable
// beside them (11 + 9 = 4 * 3 + 2 + 6), the rules leave 11 candidates and the
// QR drops the two that are redundant.
TEST(UrdfRobotTest, ScaraSelectionComesFromTheIdentifiability) {
  const StatusOr<RobotModel> robot = LoadRobotModelByName("scara_rrpr");
  ASSERT_TRUE(robot.ok()) << robot.message();
  ASSERT_EQ(robot->NumJoints(), 4);
  for (const NominalJoint& joint : robot->joints) EXPECT_TRUE(NominallyParallelAxes(joint));
  const ParameterSelection selection = SelectEstimatedOffsets(*robot);
  EXPECT_FALSE(selection.by_rules);
  EXPECT_EQ(selection.rule_candidates, 11);
  EXPECT_EQ(selection.pose_rank, 11);
  EXPECT_EQ(selection.pose_null_space, (std::vector<std::string>{"base-side tz", "tool-side tz"}));
  EXPECT_EQ(selection.minimal_count, 9);
  EXPECT_EQ(CountEstimated(selection.estimated), 9);
  EXPECT_EQ(selection.pose_rank + 9, MinimalParameterCount(*robot));
  EXPECT_EQ(selection.dropped.size(), 2u);
  for (const auto& [index, remainder] : selection.dropped) EXPECT_LT(remainder, 1e-9) << OffsetName(index);
  // No d of a parallel joint, no beta of... (rule 1 keeps them out) and nothing of the last joint.
  for (const std::string& name : EstimatedNames(selection.estimated)) {
    EXPECT_NE(name.substr(name.size() - 2), ".d") << name;
    EXPECT_NE(name.substr(0, 7), "joint4.") << name;
  }
  const std::string report = ParameterSelectionReport(*robot, selection);
  EXPECT_NE(report.find("QR with column pivoting"), std::string::npos) << report;
  EXPECT_EQ(report.find('\n'), std::string::npos) << report;
  // Small deviations in the nominal model keep the decision.
  std::mt19937 rng(31);
  for (int trial = 0; trial < 5; ++trial) {
    RobotModel perturbed = *robot;
    const std::vector<double> deviation = kinematics_test::RandomOffsets(*robot, rng, 4.0);
    for (int i = 0; i < robot->NumJoints(); ++i) {
      NominalJoint& joint = perturbed.joints[static_cast<size_t>(i)];
      joint.theta += deviation[static_cast<size_t>(5 * i + kJointTheta)];
      joint.a += deviation[static_cast<size_t>(5 * i + kJointA)];
      joint.alpha += deviation[static_cast<size_t>(5 * i + kJointAlpha)];
      joint.beta += deviation[static_cast<size_t>(5 * i + kJointBeta)];
    }
    EXPECT_EQ(DefaultEstimatedOffsets(perturbed), selection.estimated) << "trial " << trial;
  }
}

// Random chains: joint 1 on the root's z axis, then random origins (xyz, rpy)
// and axes, revolute and prismatic, fixed joints in between, a tip on the
// last axis with a random turn; some pairs of axes parallel or nearly so.
std::string RandomUrdf(std::mt19937& rng, int joints) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0), angle(-M_PI, M_PI);
  std::ostringstream text;
  text.precision(17);
  text << "<robot name=\"random\">\n<link name=\"l0\"/>\n";
  int link = 0;
  auto joint = [&](const std::string& type, const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy,
                   const Eigen::Vector3d& axis) {
    text << "<link name=\"l" << link + 1 << "\"/>\n<joint name=\"j" << link + 1 << "\" type=\"" << type
         << "\"><parent link=\"l" << link << "\"/><child link=\"l" << link + 1 << "\"/>"
         << "<origin xyz=\"" << xyz.x() << " " << xyz.y() << " " << xyz.z() << "\" rpy=\"" << rpy.x() << " "
         << rpy.y() << " " << rpy.z() << "\"/><axis xyz=\"" << axis.x() << " " << axis.y() << " " << axis.z()
         << "\"/>" << (type == "revolute" || type == "prismatic" ? "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>" : "")
         << "</joint>\n";
    ++link;
  };
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  joint(rng() % 3 == 0 ? "prismatic" : "continuous", Eigen::Vector3d(0, 0, 0.3 * unit(rng)),
        Eigen::Vector3d(0, 0, angle(rng)), Eigen::Vector3d::UnitZ());
  for (int k = 1; k < joints; ++k) {
    if (rng() % 3 == 0) joint("fixed", 0.2 * Eigen::Vector3d(unit(rng), unit(rng), unit(rng)), zero, zero);
    const int kind = static_cast<int>(rng() % 4);
    Eigen::Vector3d rpy(angle(rng), angle(rng), angle(rng));
    if (kind == 0) rpy = Eigen::Vector3d(0, 0, angle(rng));                  // parallel
    if (kind == 1) rpy = Eigen::Vector3d(0.01 * unit(rng), 0.01 * unit(rng), angle(rng));  // nearly
    joint(rng() % 5 == 0 ? "prismatic" : "revolute", 0.3 * Eigen::Vector3d(unit(rng), unit(rng), unit(rng)),
          rpy, Eigen::Vector3d::UnitZ());
  }
  joint("fixed", Eigen::Vector3d(0, 0, 0.1 * unit(rng)), Eigen::Vector3d(0, 0, angle(rng)), zero);
  text << "</robot>\n";
  return text.str();
}

TEST(UrdfRobotTest, RandomChainsConvertExactly) {
  const unsigned seed = 5;
  std::mt19937 rng(seed);
  double worst = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    const int joints = 1 + static_cast<int>(rng() % 8);
    const std::string text = RandomUrdf(rng, joints);
    const StatusOr<SerialChain> chain = SerialChainFromUrdfText(text, "random.urdf");
    ASSERT_TRUE(chain.ok()) << chain.message();
    const StatusOr<RobotModel> robot = RobotModelFromUrdfText(text, "random.urdf");
    ASSERT_TRUE(robot.ok()) << robot.message() << "\n" << text;
    ASSERT_EQ(robot->NumJoints(), joints);
    for (int k = 0; k < 10; ++k) {
      const std::vector<double> q = kinematics_test::RandomReadings(*robot, rng);
      const Rigid3d a = ChainForwardKinematics(*chain, q), b = ForwardKinematics(*robot, q);
      worst = std::max({worst, (a.translation - b.translation).norm(), RotationError(a, b)});
    }
    // The alpha~ ~ 0 rule: nearly parallel axes take Hayati's form (d~ = 0).
    for (int i = 0; i + 1 < robot->NumJoints(); ++i) {
      const NominalJoint& joint = robot->joints[static_cast<size_t>(i)];
      if (NominallyParallelAxes(joint)) {
        EXPECT_EQ(joint.d, 0.0);
      } else {
        EXPECT_EQ(joint.beta, 0.0);
      }
    }
  }
  std::printf("200 random chains (seed %u): max FK difference %.2e\n", seed, worst);
  EXPECT_LT(worst, 1e-12);
}

const char kTwoJoints[] = R"(<robot name="two">
  <link name="base"/><link name="a"/><link name="tool0"/><link name="camera"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="a"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="j2" type="continuous"><parent link="a"/><child link="tool0"/>
    <origin xyz="0.3 0 0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/></joint>
  <joint name="cam" type="fixed"><parent link="a"/><child link="camera"/></joint>
</robot>)";

TEST(UrdfRobotTest, TipLinkChoosesTheChainAndLimitsCarryOver) {
  const StatusOr<RobotModel> no_tip = RobotModelFromUrdfText(kTwoJoints, "two.urdf");
  ASSERT_FALSE(no_tip.ok());
  EXPECT_EQ(no_tip.message(),
            "two.urdf: the tree has 2 leaf links (\"camera\", \"tool0\"): give the tip, e.g. "
            "{\"urdf\": \"two.urdf\", \"tip_link\": \"camera\"}");
  const StatusOr<RobotModel> robot = RobotModelFromUrdfText(kTwoJoints, "two.urdf", "tool0");
  ASSERT_TRUE(robot.ok()) << robot.message();
  EXPECT_EQ(robot->name, "two");
  ASSERT_EQ(robot->NumJoints(), 2);
  EXPECT_TRUE(robot->joints[0].has_limits);
  EXPECT_EQ(robot->joints[0].q_min, -3.0);
  EXPECT_EQ(robot->joints[0].q_max, 3.0);
  EXPECT_FALSE(robot->joints[1].has_limits);  // continuous
  EXPECT_NEAR(robot->joints[0].d, 0.1, 1e-15);
  EXPECT_NEAR(robot->joints[0].a, 0.3, 1e-15);
  const StatusOr<RobotModel> camera = RobotModelFromUrdfText(kTwoJoints, "two.urdf", "camera");
  ASSERT_TRUE(camera.ok()) << camera.message();
  EXPECT_EQ(camera->NumJoints(), 1);
  const StatusOr<RobotModel> unknown = RobotModelFromUrdfText(kTwoJoints, "two.urdf", "flange");
  EXPECT_EQ(unknown.message(), "two.urdf: tip_link \"flange\": expected a link of the file");
}

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

// Each bad input: one line naming the file, the place and the expectation.
TEST(UrdfRobotTest, BadInputGivesOneClearLine) {
  const std::string good = kTwoJoints;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {Replace(good, "<origin xyz=\"0 0 0.1\"/>", "<origin xyz=\"0 0\"/>"),
       "two.urdf: line 4: joint \"j1\": <origin xyz>: expected 3 numbers, got \"0 0\""},
      {Replace(good, "rpy=\"1.5707963267948966 0 0\"", "rpy=\"1.57 zero 0\""),
       "two.urdf: line 6: joint \"j2\": <origin rpy>: expected 3 numbers, got \"1.57 zero 0\""},
      {Replace(good, "<limit lower=\"-3\" upper=\"3\" effort=\"1\" velocity=\"1\"/>", ""),
       "two.urdf: line 3: joint \"j1\": <limit>: expected <limit lower=\"...\" upper=\"...\"> on a revolute joint"},
      {Replace(good, "lower=\"-3\" upper=\"3\"", "lower=\"3\" upper=\"-3\""),
       "two.urdf: line 4: joint \"j1\": <limit>: expected lower < upper, got [3.000000, -3.000000]"},
      {Replace(good, "<axis xyz=\"0 0 1\"/><limit", "<axis xyz=\"0 0 0\"/><limit"),
       "two.urdf: line 4: joint \"j1\": <axis xyz>: expected a non-zero direction"},
      {Replace(good, "type=\"continuous\"", "type=\"hinge\""),
       "two.urdf: line 5: joint \"j2\": expected type fixed, revolute, continuous, prismatic, floating or "
       "planar, got \"hinge\""},
      {Replace(good, "<child link=\"tool0\"/>", "<child link=\"tool\"/>"),
       "two.urdf: line 5: joint \"j2\": expected an existing link, got \"tool\""},
      {Replace(good, "type=\"continuous\"", "type=\"floating\""),
       "two.urdf: line 5: joint \"j2\": expected a fixed, revolute, continuous or prismatic joint on the "
       "chain \"base\" -> \"tool0\", got floating"},
      {Replace(good, "<axis xyz=\"0 0 1\"/><limit", "<axis xyz=\"1 0 0\"/><limit"),
       "two.urdf: joint \"j1\" (the first moving joint) turns about (1, 0, 0) through (0, 0, 0.1) in the "
       "frame of the root link \"base\": expected the root's +z axis through its origin (the DHHM base "
       "frame is the root link; make the root a link whose z axis is joint 1's axis)"},
      {Replace(good, "<robot name=\"two\">", "<robt name=\"two\">"), "two.urdf: not valid XML: "},
  };
  for (const auto& [text, expected] : cases) {
    const StatusOr<RobotModel> robot = RobotModelFromUrdfText(text, "two.urdf", "tool0");
    ASSERT_FALSE(robot.ok()) << expected;
    EXPECT_EQ(robot.message().substr(0, expected.size()), expected);
    EXPECT_EQ(robot.message().find('\n'), std::string::npos) << robot.message();
  }
}

// A four-axis arm whose third joint mimics the second (a parallelogram:
// q3 = -1.25 q2 + 0.3), a prismatic fourth joint mimicking nothing.
const char kMimicArm[] = R"(<robot name="mimic_arm">
  <link name="base"/><link name="l1"/><link name="l2"/><link name="l3"/><link name="l4"/><link name="tool0"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.2"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.1 0.02 0.4" rpy="1.5707963267948966 0 0.1"/><axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/>
    <origin xyz="0.5 0.05 0" rpy="0 0 0.2"/><axis xyz="0 0 1"/>
    <limit lower="-4" upper="4" effort="1" velocity="1"/><mimic joint="j2" multiplier="-1.25" offset="0.3"/></joint>
  <joint name="j4" type="prismatic"><parent link="l3"/><child link="l4"/>
    <origin xyz="0.4 0 0" rpy="0 1.5707963267948966 0"/><axis xyz="0 0 1"/>
    <limit lower="-0.2" upper="0.2" effort="1" velocity="1"/></joint>
  <joint name="tool" type="fixed"><parent link="l4"/><child link="tool0"/><origin xyz="0 0 0.1"/></joint>
</robot>)";

// Issue 22's acceptance for mimic joints: the URDF with a mimic joint
// becomes a coupled model (3 readings, 4 joints) whose forward kinematics
// from the readings equals urdfdom's chain with the mimic applied there
// (q_mimic = multiplier q_followed + offset, from urdfdom's parse), below
// 1e-12 m and rad over 100 random readings.
TEST(UrdfRobotTest, MimicJointBecomesACouplingWithTheUrdfsForwardKinematics) {
  const StatusOr<RobotModel> robot = RobotModelFromUrdfText(kMimicArm, "mimic_arm.urdf");
  ASSERT_TRUE(robot.ok()) << robot.message();
  ASSERT_EQ(robot->NumJoints(), 4);
  ASSERT_EQ(robot->NumReadings(), 3);
  EXPECT_EQ(robot->coupling.reading_joints, (std::vector<int>{0, 1, 3}));
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(kMimicArm);
  ASSERT_TRUE(model);
  UrdfdomChain reference;
  for (urdf::LinkConstSharedPtr link = model->getLink("tool0"); link && link->parent_joint;
       link = model->getLink(link->parent_joint->parent_link_name)) {
    reference.joints.insert(reference.joints.begin(), link->parent_joint);
  }
  std::mt19937 rng(20261225u);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  double worst_translation = 0.0, worst_rotation = 0.0;
  for (int trial = 0; trial < 100; ++trial) {
    const std::vector<double> r = {3.0 * unit(rng), 2.0 * unit(rng), 0.2 * unit(rng)};
    // The URDF's joint values: readings in chain order, mimic joints from theirs.
    std::map<std::string, double> value;
    std::vector<double> q_urdf;
    size_t next = 0;
    for (const urdf::JointConstSharedPtr& joint : reference.joints) {
      if (joint->type == urdf::Joint::FIXED) continue;
      value[joint->name] = joint->mimic ? joint->mimic->multiplier * value.at(joint->mimic->joint_name) +
                                              joint->mimic->offset
                                        : r[next++];
      q_urdf.push_back(value[joint->name]);
    }
    const Rigid3d urdf = reference.Forward(q_urdf);
    const Rigid3d dhhm = ForwardKinematics(*robot, JointAnglesFromReadings(*robot, r));
    worst_translation = std::max(worst_translation, (urdf.translation - dhhm.translation).norm());
    worst_rotation = std::max(worst_rotation, RotationError(urdf, dhhm));
  }
  std::printf("mimic_arm.urdf: 4 joints, 3 readings, max |dt| = %.2e m, max rotation %.2e rad\n",
              worst_translation, worst_rotation);
  EXPECT_LT(worst_translation, 1e-12);
  EXPECT_LT(worst_rotation, 1e-12);
  // The parameter selection works on the coupled model (random readings).
  const ParameterSelection selection = SelectEstimatedOffsets(*robot);
  EXPECT_GT(selection.minimal_count, 0);
}

// A mimic joint that follows no moving joint of the chain, or a mimic joint:
// one line. Off the chain a mimic joint does not matter.
TEST(UrdfRobotTest, MimicJointsOfNoChainJointOrOfMimicsAreRefusedInOneLine) {
  const std::string off_chain = Replace(kTwoJoints, "<axis xyz=\"0 0 1\"/></joint>",
                                        "<axis xyz=\"0 0 1\"/><mimic joint=\"cam\" multiplier=\"-1\"/></joint>");
  const StatusOr<RobotModel> robot = RobotModelFromUrdfText(off_chain, "two.urdf", "tool0");
  ASSERT_FALSE(robot.ok());
  EXPECT_EQ(robot.message(),
            "two.urdf: line 5: joint \"j2\": <mimic joint=\"cam\">: expected a moving joint of the chain "
            "\"base\" -> \"tool0\"");
  const std::string unknown = Replace(kTwoJoints, "<axis xyz=\"0 0 1\"/></joint>",
                                      "<axis xyz=\"0 0 1\"/><mimic joint=\"j9\"/></joint>");
  EXPECT_EQ(RobotModelFromUrdfText(unknown, "two.urdf", "tool0").message(),
            "two.urdf: line 5: joint \"j2\": <mimic joint=\"j9\">: expected a moving joint of the chain "
            "\"base\" -> \"tool0\" (no joint of this name)");
  const std::string chained = Replace(kMimicArm, "<limit lower=\"-0.2\" upper=\"0.2\" effort=\"1\" velocity=\"1\"/>",
                                      "<limit lower=\"-0.2\" upper=\"0.2\" effort=\"1\" velocity=\"1\"/><mimic joint=\"j3\"/>");
  EXPECT_EQ(RobotModelFromUrdfText(chained, "mimic_arm.urdf").message(),
            "mimic_arm.urdf: line 11: joint \"j4\": <mimic joint=\"j3\">: expected a joint with its own reading, "
            "got a mimic joint (chains of mimic joints are not supported)");
  const std::string bad_multiplier = Replace(kMimicArm, "multiplier=\"-1.25\"", "multiplier=\"x\"");
  EXPECT_EQ(RobotModelFromUrdfText(bad_multiplier, "mimic_arm.urdf").message(),
            "mimic_arm.urdf: line 10: joint \"j3\": <mimic multiplier>: expected 1 number, got \"x\"");
  const std::string mimic = Replace(kTwoJoints, "<axis xyz=\"0 0 1\"/></joint>",
                                    "<axis xyz=\"0 0 1\"/><mimic joint=\"j1\" multiplier=\"-1\"/></joint>");
  EXPECT_TRUE(RobotModelFromUrdfText(mimic, "two.urdf", "camera").ok());
  const StatusOr<RobotModel> coupled = RobotModelFromUrdfText(mimic, "two.urdf", "tool0");
  ASSERT_TRUE(coupled.ok()) << coupled.message();
  EXPECT_EQ(coupled->NumReadings(), 1);
}

TEST(UrdfRobotTest, ChainsOfMoreThanEightJointsAreRefused) {
  std::ostringstream text;
  text << "<robot name=\"long\"><link name=\"l0\"/>";
  for (int k = 1; k <= 9; ++k) {
    text << "<link name=\"l" << k << "\"/><joint name=\"j" << k << "\" type=\"continuous\"><parent link=\"l"
         << k - 1 << "\"/><child link=\"l" << k << "\"/><origin xyz=\"0 0 0.1\"/><axis xyz=\"0 0 1\"/></joint>";
  }
  text << "</robot>";
  const StatusOr<RobotModel> robot = RobotModelFromUrdfText(text.str(), "long.urdf");
  EXPECT_EQ(robot.message(), "long.urdf: the chain \"l0\" -> \"l9\" has 9 moving joints: expected 1 to 8");
}

TEST(UrdfRobotTest, TipOffTheAxisMustBeADhhmFrame) {
  // Tip 0.1 m off the last axis and turned about the axis: no eq. (5) frame.
  const std::string text = Replace(kTwoJoints, "<joint name=\"cam\" type=\"fixed\"><parent link=\"a\"/>",
                                   "<joint name=\"cam\" type=\"fixed\"><parent link=\"tool0\"/>"
                                   "<origin xyz=\"0.1 0 0\" rpy=\"0 0 0.3\"/>");
  const StatusOr<RobotModel> turned = RobotModelFromUrdfText(text, "two.urdf", "camera");
  ASSERT_FALSE(turned.ok());
  EXPECT_EQ(turned.message().substr(0, 34), "two.urdf: tip link \"camera\": expec");
  // Off the axis and turned about the offset (alpha of eq. 5): accepted.
  const std::string fits = Replace(text, "rpy=\"0 0 0.3\"", "rpy=\"0.3 0 0\"");
  const StatusOr<RobotModel> robot = RobotModelFromUrdfText(fits, "two.urdf", "camera");
  ASSERT_TRUE(robot.ok()) << robot.message();
}

}  // namespace
}  // namespace robocal
