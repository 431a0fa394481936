#include "robocal/parameter_selection.h"

#include <algorithm>

#include <random>
#include <set>

#include <gtest/gtest.h>

#include "kinematics_test_util.h"
#include "robocal/kinematics.h"
#include "robocal/parameter_blocks.h"

namespace robocal {
namespace {

using kinematics_test::AllRobotNames;
using kinematics_test::LoadTestRobot;

std::set<std::string> EstimatedNames(const std::vector<bool>& estimated) {
  std::set<std::string> names;
  for (size_t i = 0; i < estimated.size(); ++i) {
    if (estimated[i]) names.insert(OffsetName(static_cast<int>(i)));
  }
  return names;
}

// The 18 offsets of the paper's real UR3e calibration (NOTES.md, Tables 3-6).
TEST(ParameterSelectionTest, Ur5eEstimatesThePapersEighteenOffsets) {
  const RobotModel robot = LoadTestRobot("ur5e");
  const std::vector<bool> estimated = DefaultEstimatedOffsets(robot);
  ASSERT_EQ(estimated.size(), 30u);
  // 30 offsets - 6 (one of d/beta per joint) - 2 (theta1, d1) - 4 (joint 6) = 18.
  EXPECT_EQ(CountEstimated(estimated), 18);
  const std::set<std::string> expected = {
      "joint1.a", "joint1.alpha", "joint2.theta", "joint2.a", "joint2.alpha", "joint2.beta",
      "joint3.theta", "joint3.a", "joint3.alpha", "joint3.beta", "joint4.theta", "joint4.d",
      "joint4.a", "joint4.alpha", "joint5.theta", "joint5.d", "joint5.a", "joint5.alpha"};
  EXPECT_EQ(EstimatedNames(estimated), expected);
}

// 12 pose parameters + estimated offsets = 4r + 2p + 6, and that set has full
// rank (minimal) while all 5n offsets add no rank (complete).
TEST(ParameterSelectionTest, DefaultSelectionIsMinimalAndCompleteForEveryShippedRobot) {
  for (const std::string& name : AllRobotNames()) {
    const RobotModel robot = LoadTestRobot(name);
    const std::vector<bool> estimated = DefaultEstimatedOffsets(robot);
    const int count = CountEstimated(estimated);
    EXPECT_EQ(12 + count, MinimalParameterCount(robot)) << name;
    EXPECT_EQ(PoseJacobianRank(robot, estimated), 12 + count) << name;
    const std::vector<bool> all(estimated.size(), true);
    EXPECT_EQ(PoseJacobianRank(robot, all), MinimalParameterCount(robot)) << name;
  }
}

TEST(ParameterSelectionTest, LinearTrackDropsTheUnobservableTrackPosition) {
  const RobotModel robot = LoadTestRobot("ur5e_on_linear_track");
  ASSERT_EQ(robot.NumPrismatic(), 1);
  ASSERT_EQ(robot.NumRevolute(), 6);
  const std::vector<bool> estimated = DefaultEstimatedOffsets(robot);
  // 4 * 6 + 2 * 1 + 6 - 12 = 20.
  EXPECT_EQ(CountEstimated(estimated), 20);
  const std::set<std::string> names = EstimatedNames(estimated);
  // The track's direction (alpha1) and the arm's base angle (theta2) are
  // identifiable; the track's lateral position (a1) and the arm's height (d2)
  // are not: translations commute with the slide and go into the world-base pose.
  EXPECT_EQ(names.count("joint1.alpha"), 1u);
  EXPECT_EQ(names.count("joint2.theta"), 1u);
  EXPECT_EQ(names.count("joint1.a"), 0u);
  EXPECT_EQ(names.count("joint2.d"), 0u);
  EXPECT_EQ(names.count("joint7.theta"), 0u);
}

// The body-frame error e(xi_b, xi_t, Delta) of PoseOffsetJacobian, in double.
Eigen::Matrix<double, 6, 1> BodyError(const RobotModel& robot, const std::vector<double>& q,
                                      const std::vector<double>& parameters) {
  const int n = robot.NumJoints();
  const std::vector<double> offsets(parameters.begin() + 12, parameters.end());
  const Rigid3d E = ForwardKinematics(robot, q).Inverse() * RigidFromPose(parameters.data()) *
                    ForwardKinematics(robot, q, offsets) * RigidFromPose(parameters.data() + 6);
  Eigen::Matrix<double, 6, 1> e;
  const Eigen::Matrix3d& r = E.rotation;
  e << E.translation, (r(2, 1) - r(1, 2)) / 2, (r(0, 2) - r(2, 0)) / 2, (r(1, 0) - r(0, 1)) / 2;
  EXPECT_EQ(static_cast<int>(offsets.size()), 5 * n);
  return e;
}

TEST(ParameterSelectionTest, PoseOffsetJacobianMatchesCentralDifferences) {
  for (const std::string& name : {std::string("ur5e"), std::string("ur5e_on_linear_track")}) {
    const RobotModel robot = LoadTestRobot(name);
    std::mt19937 rng(41);
    const std::vector<std::vector<double>> configurations = {
        kinematics_test::RandomReadings(robot, rng), kinematics_test::RandomReadings(robot, rng)};
    const Eigen::MatrixXd J = PoseOffsetJacobian(robot, configurations);
    const int columns = 12 + 5 * robot.NumJoints();
    ASSERT_EQ(J.rows(), 12);
    ASSERT_EQ(J.cols(), columns);
    const double h = 1e-6;
    for (size_t k = 0; k < configurations.size(); ++k) {
      for (int c = 0; c < columns; ++c) {
        std::vector<double> plus(static_cast<size_t>(columns), 0.0), minus = plus;
        plus[static_cast<size_t>(c)] = h;
        minus[static_cast<size_t>(c)] = -h;
        const Eigen::Matrix<double, 6, 1> numeric =
            (BodyError(robot, configurations[k], plus) - BodyError(robot, configurations[k], minus)) /
            (2 * h);
        const Eigen::Matrix<double, 6, 1> analytic = J.block<6, 1>(static_cast<Eigen::Index>(6 * k), c);
        EXPECT_LT((analytic - numeric).norm(), 1e-6 * std::max(1.0, numeric.norm()))
            << name << " configuration " << k << " column " << c;
      }
    }
  }
}

TEST(ParameterSelectionTest, FreeingADegenerateOffsetLosesRank) {
  const RobotModel robot = LoadTestRobot("ur5e");
  std::vector<bool> estimated = DefaultEstimatedOffsets(robot);
  for (const char* name : {"joint1.theta", "joint6.a"}) {
    estimated[static_cast<size_t>(OffsetIndexFromName(robot, name).value())] = true;
  }
  EXPECT_EQ(CountEstimated(estimated), 20);
  EXPECT_EQ(PoseJacobianRank(robot, estimated), 12 + 18);
}

TEST(ParameterSelectionTest, DecisionComesFromTheNominalAlphaNotTheName) {
  RobotModel robot = LoadTestRobot("ur5e");
  robot.name = "something_else";
  robot.joints[1].alpha = 0.01;  // still nominally parallel
  EXPECT_TRUE(NominallyParallelAxes(robot.joints[1]));
  robot.joints[1].alpha = 0.2;
  EXPECT_FALSE(NominallyParallelAxes(robot.joints[1]));
  const std::vector<bool> estimated = DefaultEstimatedOffsets(robot);
  EXPECT_TRUE(estimated[kParametersPerJoint * 1 + kJointD]);
  EXPECT_FALSE(estimated[kParametersPerJoint * 1 + kJointBeta]);
}

// Datasets written with --fixed-at truth carry small true deviations in the
// nominal model; the selection must not change because of them.
TEST(ParameterSelectionTest, SmallNominalDeviationsKeepTheSelection) {
  for (const std::string& name : AllRobotNames()) {
    const RobotModel nominal = LoadTestRobot(name);
    const std::vector<bool> expected = DefaultEstimatedOffsets(nominal);
    const unsigned seed = 31;
    std::mt19937 rng(seed);
    for (int trial = 0; trial < 5; ++trial) {
      RobotModel perturbed = nominal;
      const std::vector<double> deviation = kinematics_test::RandomOffsets(nominal, rng, 4.0);
      for (int i = 0; i < nominal.NumJoints(); ++i) {
        NominalJoint& joint = perturbed.joints[static_cast<size_t>(i)];
        joint.theta += deviation[static_cast<size_t>(5 * i + kJointTheta)];
        joint.d += deviation[static_cast<size_t>(5 * i + kJointD)];
        joint.a += deviation[static_cast<size_t>(5 * i + kJointA)];
        joint.alpha += deviation[static_cast<size_t>(5 * i + kJointAlpha)];
        joint.beta += deviation[static_cast<size_t>(5 * i + kJointBeta)];
      }
      EXPECT_EQ(DefaultEstimatedOffsets(perturbed), expected)
          << name << " seed " << seed << " trial " << trial;
    }
  }
}

// A UR5e system with one station and a two-parameter camera, for the fix /
// free merge (parameter_blocks.h ApplyFixFree).
SystemState FixFreeState() {
  SystemState state;
  state.robot = LoadTestRobot("ur5e");
  state.world_base.assign(1, Pose6d::Zero());
  state.intrinsic_names = {"c", "sy"};
  state.intrinsic_units = {"m", "m/px"};
  state.intrinsic_fixed_by_default = {false, true};
  state.intrinsics = {0.008, 5.2e-6};
  return state;
}

TEST(ParameterSelectionTest, FixAndFreeByName) {
  const SystemState state = FixFreeState();
  const std::vector<std::string> defaults = DefaultFreeParameterNames(state, true);
  ASSERT_EQ(defaults.size(), 18u + 6 + 6 + 1);
  const StatusOr<std::vector<std::string>> merged =
      ApplyFixFree(state, defaults, {"joint2.beta", "camera.c"}, {"joint6.theta", "camera.sy"},
                   "--fix/--free");
  ASSERT_TRUE(merged.ok()) << merged.message();
  const auto has = [&](const std::string& name) {
    return std::find(merged->begin(), merged->end(), name) != merged->end();
  };
  EXPECT_FALSE(has("joint2.beta"));
  EXPECT_FALSE(has("camera.c"));
  EXPECT_TRUE(has("joint6.theta"));
  EXPECT_TRUE(has("camera.sy"));
  EXPECT_EQ(merged->size(), defaults.size());
  // Canonical order, whatever the order of the lists.
  std::vector<std::string> canonical;
  for (const NamedValue& value : FlattenState(state)) {
    if (has(value.name)) canonical.push_back(value.name);
  }
  EXPECT_EQ(*merged, canonical);
  // A later source overrides an earlier one.
  const StatusOr<std::vector<std::string>> again =
      ApplyFixFree(state, *merged, {"joint6.theta"}, {"joint2.beta"}, "--fix/--free");
  ASSERT_TRUE(again.ok()) << again.message();
  EXPECT_EQ(std::count(again->begin(), again->end(), "joint6.theta"), 0);
  EXPECT_EQ(std::count(again->begin(), again->end(), "joint2.beta"), 1);
}

TEST(ParameterSelectionTest, UnknownNamesAreErrorsNamingThem) {
  const SystemState state = FixFreeState();
  const std::vector<std::string> defaults = DefaultFreeParameterNames(state, true);
  for (const std::string bad : {"joint7.theta", "joint0.a", "joint2.length", "joint2", "jointx.a",
                                 "joint2.theta.x", "world_base[1].tx", "camera.kappa",
                                 "hand_eye.delta"}) {
    const StatusOr<std::vector<std::string>> merged =
        ApplyFixFree(state, defaults, {"joint3.a", bad}, {}, "dataset.json: calibration.fix");
    ASSERT_FALSE(merged.ok()) << bad;
    EXPECT_NE(merged.message().find("\"" + std::string(bad) + "\""), std::string::npos)
        << merged.message();
    EXPECT_EQ(merged.message().rfind("dataset.json: calibration.fix: ", 0), 0u)
        << merged.message();
  }
  const StatusOr<std::vector<std::string>> both =
      ApplyFixFree(state, defaults, {"joint2.a"}, {"joint2.a"}, "--fix/--free");
  ASSERT_FALSE(both.ok());
  EXPECT_NE(both.message().find("\"joint2.a\" is in both fix and free"), std::string::npos)
      << both.message();
}

TEST(ParameterSelectionTest, OffsetNamesRoundTrip) {
  const RobotModel robot = LoadTestRobot("ur5e_on_linear_track");
  for (int index = 0; index < kParametersPerJoint * robot.NumJoints(); ++index) {
    const StatusOr<int> back = OffsetIndexFromName(robot, OffsetName(index));
    ASSERT_TRUE(back.ok()) << back.message();
    EXPECT_EQ(*back, index);
  }
  EXPECT_EQ(OffsetName(0), "joint1.theta");
  EXPECT_EQ(OffsetName(34), "joint7.beta");
}

}  // namespace
}  // namespace robocal
