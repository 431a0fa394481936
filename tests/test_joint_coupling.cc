// Coupled joints (robot_model.h JointCoupling, joint_coupling.h;
// docs/kinematics.md "Coupled joints"): q = C r + q0 from the controller's
// readings r to the model's joint angles q. The FANUC-style parallelogram
// coupling against the uncoupled model fed the converted angles, the reader's
// and the dataset's errors, the identity fast path.
#include "robocal/joint_coupling.h"

#include <cstdio>
#include <fstream>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "dataset_test_util.h"
#include "kinematics_test_util.h"
#include "robocal/dataset.h"
#include "robocal/kinematics.h"
#include "robocal/parameter_selection.h"
#include "robocal/robot_io.h"

namespace robocal {
namespace {

constexpr double kDeg = M_PI / 180.0;

double RotationError(const Rigid3d& a, const Rigid3d& b) {
  return Eigen::AngleAxisd(a.rotation.transpose() * b.rotation).angle();
}

// The robot JSON text of ur5e with `coupling` (a JSON object) added.
std::string Ur5eWithCoupling(const std::string& coupling) {
  std::string text = RobotModelToJson(kinematics_test::LoadTestRobot("ur5e"));
  text.insert(text.rfind('}'), ", \"joint_coupling\": " + coupling + "\n");
  return text;
}

// The shipped example arm: the controller reports J3 relative to the horizon,
// so q3 = r3 - r2 and q_i = r_i for the others. Its forward kinematics from
// readings equals that of the same arm without coupling fed those angles,
// computed here by hand, over 100 random readings; the readings come back.
TEST(CoupledRobotTest, ParallelogramCouplingEqualsTheUncoupledModelFedTheConvertedAngles) {
  const RobotModel coupled = kinematics_test::LoadTestRobot("fanuc_parallelogram_example");
  ASSERT_TRUE(coupled.Coupled());
  ASSERT_EQ(coupled.NumReadings(), 6);
  RobotModel uncoupled = coupled;
  uncoupled.coupling = JointCoupling();
  std::mt19937 rng(20261225u);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  double worst_translation = 0.0, worst_rotation = 0.0, worst_readings = 0.0;
  for (int trial = 0; trial < 100; ++trial) {
    std::vector<double> r(6);
    for (double& value : r) value = angle(rng);
    std::vector<double> offsets = kinematics_test::RandomOffsets(coupled, rng);
    const std::vector<double> by_hand = {r[0], r[1], r[2] - r[1], r[3], r[4], r[5]};
    const std::vector<double> q = JointAnglesFromReadings(coupled, r);
    const Rigid3d T_coupled = ForwardKinematics(coupled, q, offsets);
    const Rigid3d T_uncoupled = ForwardKinematics(uncoupled, by_hand, offsets);
    worst_translation = std::max(worst_translation, (T_coupled.translation - T_uncoupled.translation).norm());
    worst_rotation = std::max(worst_rotation, RotationError(T_coupled, T_uncoupled));
    const std::vector<double> back = ReadingsFromJointAngles(coupled, q);
    for (int k = 0; k < 6; ++k) worst_readings = std::max(worst_readings, std::abs(back[k] - r[k]));
  }
  std::printf("parallelogram coupling: max |dt| %.2e m, max rotation %.2e rad, max |r(q(r)) - r| %.2e rad\n",
              worst_translation, worst_rotation, worst_readings);
  EXPECT_LT(worst_translation, 1e-12);
  EXPECT_LT(worst_rotation, 1e-12);
  EXPECT_LT(worst_readings, 1e-12);
}

// Without coupling the conversions hand back their input (the fast path).
TEST(CoupledRobotTest, WithoutCouplingReadingsAreTheJointAngles) {
  const RobotModel robot = kinematics_test::LoadTestRobot("ur5e");
  EXPECT_FALSE(robot.Coupled());
  EXPECT_EQ(robot.NumReadings(), 6);
  const std::vector<double> q = {0.1, -0.2, 0.3, 1.0 / 3.0, -0.5, 0.6};
  EXPECT_EQ(JointAnglesFromReadings(robot, q), q);
  EXPECT_EQ(ReadingsFromJointAngles(robot, q), q);
  EXPECT_EQ(ReachableJointAngles(robot, q), q);
  EXPECT_EQ(JointCouplingProblem(robot), "");
}

// The file format: matrix, reading_joints (1-based), offset_deg; written and
// read back; fewer readings than joints need reading_joints.
TEST(CoupledRobotTest, CouplingFileFormatRoundTripsAndConverts) {
  const std::string text = Ur5eWithCoupling(
      "{\"matrix\": [[1,0,0,0,0],[0,1,0,0,0],[0,-1,0,0,0],[0,0,1,0,0],[0,0,0,1,0],[0,0,0,0,1]],"
      " \"reading_joints\": [1, 2, 4, 5, 6], \"offset_deg\": [0, 0, 10, 0, 0, 0]}");
  const StatusOr<RobotModel> robot = RobotModelFromJsonText(text, "coupled.json");
  ASSERT_TRUE(robot.ok()) << robot.message();
  EXPECT_EQ(robot->NumJoints(), 6);
  EXPECT_EQ(robot->NumReadings(), 5);
  const std::vector<double> q = JointAnglesFromReadings(*robot, {0.1, 0.2, 0.3, 0.4, 0.5});
  const std::vector<double> expected = {0.1, 0.2, -0.2 + 10 * kDeg, 0.3, 0.4, 0.5};
  for (int j = 0; j < 6; ++j) EXPECT_NEAR(q[j], expected[j], 1e-15) << j;
  const StatusOr<RobotModel> again = RobotModelFromJsonText(RobotModelToJson(*robot), "again.json");
  ASSERT_TRUE(again.ok()) << again.message();
  EXPECT_EQ(again->coupling.matrix, robot->coupling.matrix);
  EXPECT_EQ(again->coupling.offset, robot->coupling.offset);
  EXPECT_EQ(again->coupling.reading_joints, robot->coupling.reading_joints);
  // m < n: the readings of angles off the coupled set are the least-squares
  // ones, and ReachableJointAngles puts them back on it.
  const std::vector<double> reachable = ReachableJointAngles(*robot, {0.1, 0.2, 0.0, 0.3, 0.4, 0.5});
  EXPECT_NEAR(reachable[2], -reachable[1] + 10 * kDeg, 1e-15);
}

void ExpectCouplingError(const std::string& coupling, const std::string& expected) {
  const StatusOr<RobotModel> robot = RobotModelFromJsonText(Ur5eWithCoupling(coupling), "bad.json");
  ASSERT_FALSE(robot.ok()) << coupling;
  EXPECT_NE(robot.message().find(expected), std::string::npos) << robot.message();
  EXPECT_EQ(robot.message().rfind("bad.json: joint_coupling", 0), 0u) << robot.message();
  EXPECT_EQ(robot.message().find('\n'), std::string::npos) << robot.message();
  std::printf("%s\n", robot.message().c_str());
}

// Wrong sizes, non-finite values, rank deficiency, missing reading_joints:
// one line naming the file, the field and what was expected.
TEST(CoupledRobotTest, BadCouplingsGiveOneLineNamingTheField) {
  const std::string identity_rows = "[1,0,0,0,0,0],[0,1,0,0,0,0],[0,0,1,0,0,0],[0,0,0,1,0,0],[0,0,0,0,1,0]";
  ExpectCouplingError("{\"matrix\": [" + identity_rows + "]}",
                      "joint_coupling.matrix: expected an array of 6 rows (one per joint)");
  ExpectCouplingError("{\"matrix\": [" + identity_rows + ", [0,0,0,0,1]]}",
                      "joint_coupling.matrix[5]: expected a row of 6 numbers");
  ExpectCouplingError("{\"matrix\": [" + identity_rows + ", [0,0,0,0,0,\"1\"]]}",
                      "joint_coupling.matrix[5][5]: expected a number");
  ExpectCouplingError("{\"matrix\": [" + identity_rows + ", [0,0,0,0,1,0]]}",
                      "joint_coupling.matrix: expected a 6 x 6 matrix of rank 6 (every reading identifiable)");
  ExpectCouplingError("{\"matrix\": [[1,0],[0,1],[1,1],[0,0],[0,0],[0,0]]}",
                      "joint_coupling.reading_joints: expected the joint (1 to 6) of each of the 2 readings");
  ExpectCouplingError("{\"matrix\": [[1,0],[0,1],[1,1],[0,0],[0,0],[0,0]], \"reading_joints\": [2, 1]}",
                      "joint_coupling.reading_joints: expected an array of 2 strictly increasing joint numbers");
  ExpectCouplingError("{\"matrix\": [" + identity_rows + ", [0,0,0,0,0,1]], \"offset_deg\": [0, 0]}",
                      "joint_coupling.offset_deg: expected an array of 6 numbers (one per joint)");
  ExpectCouplingError("{\"matrix\": [" + identity_rows + ", [0,0,0,0,0,1]], \"scale\": 1}",
                      "joint_coupling.scale");
  // JSON has no infinity: 1e400 is refused by the parser in one line; a model
  // built in code is checked by JointCouplingProblem.
  const StatusOr<RobotModel> huge =
      RobotModelFromJsonText(Ur5eWithCoupling("{\"matrix\": [" + identity_rows + ", [0,0,0,0,0,1e400]]}"), "bad.json");
  ASSERT_FALSE(huge.ok());
  EXPECT_EQ(huge.message().rfind("bad.json: ", 0), 0u) << huge.message();
  EXPECT_EQ(huge.message().find('\n'), std::string::npos) << huge.message();
  RobotModel robot = kinematics_test::LoadTestRobot("fanuc_parallelogram_example");
  robot.coupling.matrix[7] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(JointCouplingProblem(robot), "expected finite factors in the matrix");
}

// A dataset's captures carry the m readings: the wrong count is one line
// naming the capture; the loaded capture holds the angles q = C r + q0, and a
// saved dataset writes the readings again.
TEST(CoupledRobotTest, DatasetCarriesReadingsAndRefusesTheWrongCount) {
  const std::string robot_json = Ur5eWithCoupling(
      "{\"matrix\": [[1,0,0,0,0],[0,1,0,0,0],[0,-1,0,0,0],[0,0,1,0,0],[0,0,0,1,0],[0,0,0,0,1]],"
      " \"reading_joints\": [1, 2, 4, 5, 6]}");
  const auto dataset_text = [&](const std::string& joints_deg) {
    return "{\"format\": \"robocal-dataset\", \"version\": 1, \"robot\": " + robot_json +
           ", \"sensor\": {\"plugin\": \"camera\", \"image_size_px\": [1280, 1024], \"distortion\": \"division\","
           " \"start\": {\"c\": 0.008, \"kappa\": 0, \"sx\": 5.2e-6, \"sy\": 5.2e-6, \"cx\": 640, \"cy\": 512}},"
           " \"target\": {\"control_points\": [[0, 0, 0, 0], [1, 0.04, 0, 0], [2, 0, 0.04, 0]]},"
           " \"stations\": [{\"captures\": [{\"joints_deg\": " + joints_deg +
           ", \"points\": [[0, 516.9, 635.1], [1, 640.0, 635.1], [2, 516.9, 512.6]]}]}]}";
  };
  const std::filesystem::path folder = dataset_test::ScratchFolder();
  const std::string wrong = dataset_test::WriteText(folder / "wrong.json", dataset_text("[10, -20, 30, 40, 50, 60]"));
  const StatusOr<Dataset> refused = LoadDataset(wrong);
  ASSERT_FALSE(refused.ok());
  std::printf("%s\n", refused.message().c_str());
  EXPECT_NE(refused.message().find("stations[0].captures[0].joints_deg: expected an array of 5 numbers (robot "
                                   "ur5e has 5 joint readings for its 6 coupled joints)"),
            std::string::npos)
      << refused.message();
  EXPECT_EQ(refused.message().find('\n'), std::string::npos);

  const std::string right = dataset_test::WriteText(folder / "right.json", dataset_text("[10, -20, 30, 40, 50]"));
  const StatusOr<Dataset> dataset = LoadDataset(right);
  ASSERT_TRUE(dataset.ok()) << dataset.message();
  const std::vector<double>& q = *dataset->stations[0].captures[0].joints;
  ASSERT_EQ(q.size(), 6u);
  EXPECT_NEAR(q[1], -20 * kDeg, 1e-15);
  EXPECT_NEAR(q[2], 20 * kDeg, 1e-15);
  EXPECT_NEAR(q[3], 30 * kDeg, 1e-15);
  const std::string saved = (folder / "saved.json").string();
  ASSERT_TRUE(SaveDataset(*dataset, saved).ok());
  const nlohmann::json document = dataset_test::ReadJsonFile(saved);
  const nlohmann::json& readings = document["stations"][0]["captures"][0]["joints"];
  ASSERT_EQ(readings.size(), 5u);
  EXPECT_NEAR(readings[2].get<double>(), 30 * kDeg, 1e-15);
  const StatusOr<Dataset> reloaded = LoadDataset(saved);
  ASSERT_TRUE(reloaded.ok()) << reloaded.message();
  for (int j = 0; j < 6; ++j) EXPECT_NEAR((*reloaded->stations[0].captures[0].joints)[j], q[j], 1e-15);
}

// The parameter selection draws random readings and converts them: on the
// example arm (square C) it selects what the uncoupled arm selects.
TEST(CoupledRobotTest, SelectionOnTheCoupledModelMatchesTheUncoupledForASquareCoupling) {
  const RobotModel coupled = kinematics_test::LoadTestRobot("fanuc_parallelogram_example");
  RobotModel uncoupled = coupled;
  uncoupled.coupling = JointCoupling();
  EXPECT_EQ(DefaultEstimatedOffsets(coupled), DefaultEstimatedOffsets(uncoupled));
  EXPECT_EQ(SelectEstimatedOffsets(coupled).pose_rank, SelectEstimatedOffsets(uncoupled).pose_rank);
}

}  // namespace
}  // namespace robocal
