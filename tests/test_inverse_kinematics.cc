#include "robocal/inverse_kinematics.h"

#include <random>

#include <Eigen/SVD>
#include <gtest/gtest.h>

#include "kinematics_test_util.h"
#include "robocal/kinematics.h"
#include "robocal/kinematics_jacobian.h"

namespace robocal {
namespace {

using kinematics_test::LoadTestRobot;
using kinematics_test::RandomOffsets;
using kinematics_test::RandomReadings;

double TranslationError(const Rigid3d& a, const Rigid3d& b) {
  return (a.translation - b.translation).norm();
}
double RotationError(const Rigid3d& a, const Rigid3d& b) {
  return RotationVector(a.rotation * b.rotation.transpose()).norm();
}

double Distance(const std::vector<double>& a, const std::vector<double>& b) {
  double sum = 0.0;
  for (size_t i = 0; i < a.size(); ++i) sum += (a[i] - b[i]) * (a[i] - b[i]);
  return std::sqrt(sum);
}

const std::vector<std::string> kUrNames = {"ur3e", "ur5e", "ur10e", "ur16e"};

TEST(InverseKinematicsTest, ShippedUrModelsAreUrLikeTheTrackIsNot) {
  for (const std::string& name : kUrNames) EXPECT_TRUE(IsUrLike(LoadTestRobot(name))) << name;
  EXPECT_FALSE(IsUrLike(LoadTestRobot("ur5e_on_linear_track")));
}

// Every analytic solution reproduces the pose, and one is the configuration
// the pose came from.
TEST(InverseKinematicsTest, UrAnalyticSolutionsReproduceThePose) {
  for (const std::string& name : kUrNames) {
    const RobotModel robot = LoadTestRobot(name);
    const unsigned seed = 101;
    std::mt19937 rng(seed);
    int with_eight = 0;
    for (int trial = 0; trial < 100; ++trial) {
      const std::vector<double> q = RandomReadings(robot, rng);
      const Rigid3d target = ForwardKinematics(robot, q);
      const std::vector<std::vector<double>> solutions = UrInverseKinematics(robot, target);
      // Up to 8 (2 shoulder x 2 wrist x 2 elbow); a branch may be out of reach.
      EXPECT_GE(solutions.size(), 2u) << name << " seed " << seed << " trial " << trial;
      EXPECT_LE(solutions.size(), 8u);
      EXPECT_EQ(solutions.size() % 2, 0u);
      if (solutions.size() == 8) ++with_eight;
      double nearest = 1e9;
      for (const std::vector<double>& s : solutions) {
        const Rigid3d T = ForwardKinematics(robot, s);
        EXPECT_LT(TranslationError(T, target), 1e-10) << name << " trial " << trial;
        EXPECT_LT(RotationError(T, target), 1e-10) << name << " trial " << trial;
        double distance = 0.0;
        for (size_t i = 0; i < 6; ++i) distance += std::abs(WrapAngle(s[i] - q[i]));
        nearest = std::min(nearest, distance);
      }
      EXPECT_LT(nearest, 1e-7) << name << " trial " << trial;
    }
    EXPECT_GE(with_eight, 10) << name << ": all 8 branches are found for some poses";
  }
}

// FK then IK recovers the pose (1e-10) for the nominal and a calibrated model,
// from a random seed (any of the 8 branches may be returned) and from a seed
// near the truth (then the truth itself is returned).
TEST(InverseKinematicsTest, RecoversPosesOfNominalAndCalibratedUrModels) {
  for (const std::string& name : kUrNames) {
    const RobotModel robot = LoadTestRobot(name);
    const unsigned seed = 202;
    std::mt19937 rng(seed);
    int other_branch = 0;
    for (int trial = 0; trial < 40; ++trial) {
      const std::vector<double> offsets =
          trial % 2 == 0 ? std::vector<double>() : RandomOffsets(robot, rng, 4.0);
      const std::vector<double> q = RandomReadings(robot, rng);
      const Rigid3d target = ForwardKinematics(robot, q, offsets);
      const std::vector<double> random_seed = RandomReadings(robot, rng);
      const StatusOr<std::vector<double>> solved =
          SolveInverseKinematics(robot, offsets, target, random_seed);
      ASSERT_TRUE(solved.ok()) << name << " seed " << seed << " trial " << trial << ": "
                               << solved.message();
      const Rigid3d T = ForwardKinematics(robot, *solved, offsets);
      EXPECT_LT(TranslationError(T, target), 1e-10) << name << " trial " << trial;
      EXPECT_LT(RotationError(T, target), 1e-10) << name << " trial " << trial;

      std::vector<double> near_seed = q;
      for (double& value : near_seed) value += 0.05;
      const StatusOr<std::vector<double>> near =
          SolveInverseKinematics(robot, offsets, target, near_seed);
      ASSERT_TRUE(near.ok()) << near.message();
      // Nearest to the seed: never farther than the generating configuration,
      // unless that is close to a singularity, where branches merge and the
      // local refinement may land on the neighbouring one.
      const Eigen::JacobiSVD<Eigen::MatrixXd> svd(JointJacobian(robot, q, offsets));
      const double smallest_singular_value = svd.singularValues()(5);
      if (smallest_singular_value > 0.02) {
        EXPECT_LE(Distance(*near, near_seed), Distance(q, near_seed) + 1e-9)
            << name << " trial " << trial << " sigma_min " << smallest_singular_value;
      }
      EXPECT_LT(TranslationError(ForwardKinematics(robot, *near, offsets), target), 1e-10);
      if (Distance(*near, q) > 1e-8) ++other_branch;
    }
    EXPECT_LE(other_branch, 4) << name << ": mostly the generating configuration itself";
  }
}

TEST(InverseKinematicsTest, RecoversPosesOfTheLinearTrackRobot) {
  const RobotModel robot = LoadTestRobot("ur5e_on_linear_track");
  const unsigned seed = 303;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> noise(-0.2, 0.2);
  for (int trial = 0; trial < 40; ++trial) {
    const std::vector<double> offsets =
        trial % 2 == 0 ? std::vector<double>() : RandomOffsets(robot, rng, 4.0);
    const std::vector<double> q = RandomReadings(robot, rng);
    const Rigid3d target = ForwardKinematics(robot, q, offsets);
    // Trials 0, 1 mod 4: a seed near the truth; 2, 3 mod 4: a random seed.
    std::vector<double> start = q;
    for (double& value : start) value += noise(rng);
    if (trial % 4 >= 2) start = RandomReadings(robot, rng);
    const StatusOr<std::vector<double>> solved = SolveInverseKinematics(robot, offsets, target, start);
    ASSERT_TRUE(solved.ok()) << "seed " << seed << " trial " << trial << ": " << solved.message();
    const Rigid3d T = ForwardKinematics(robot, *solved, offsets);
    EXPECT_LT(TranslationError(T, target), 1e-10) << "trial " << trial;
    EXPECT_LT(RotationError(T, target), 1e-10) << "trial " << trial;
  }
}

TEST(InverseKinematicsTest, WristSingularityStillSolves) {
  const RobotModel robot = LoadTestRobot("ur5e");
  const std::vector<double> q = {0.3, -1.2, 1.1, -0.4, 0.0, 0.7};  // sin(theta5) = 0
  const Rigid3d target = ForwardKinematics(robot, q);
  const StatusOr<std::vector<double>> solved =
      SolveInverseKinematics(robot, {}, target, std::vector<double>(6, 0.1));
  ASSERT_TRUE(solved.ok()) << solved.message();
  const Rigid3d T = ForwardKinematics(robot, *solved);
  EXPECT_LT(TranslationError(T, target), 1e-10);
  EXPECT_LT(RotationError(T, target), 1e-10);
}

TEST(InverseKinematicsTest, UnreachableTargetIsAnError) {
  // 5 m from the base: beyond the arm's reach (along the base z axis for the
  // UR5e, across the track for the track robot, whose slide is base z).
  for (const std::string name : {"ur5e", "ur5e_on_linear_track"}) {
    const RobotModel robot = LoadTestRobot(name);
    Rigid3d target;
    target.translation = robot.NumPrismatic() > 0 ? Eigen::Vector3d(5.0, 0.0, 0.0)
                                                  : Eigen::Vector3d(0.5, 0.5, 5.0);
    if (IsUrLike(robot)) {
      EXPECT_TRUE(UrInverseKinematics(robot, target).empty());
    }
    InverseKinematicsOptions options;
    options.restarts = 5;
    const StatusOr<std::vector<double>> solved = SolveInverseKinematics(
        robot, {}, target, std::vector<double>(static_cast<size_t>(robot.NumJoints()), 0.0), options);
    ASSERT_FALSE(solved.ok()) << name;
    EXPECT_NE(solved.message().find("not reachable"), std::string::npos) << solved.message();
  }
}

TEST(InverseKinematicsTest, RefineConvergesToTheRequestedTolerance) {
  const RobotModel robot = LoadTestRobot("ur10e");
  std::mt19937 rng(404);
  const std::vector<double> offsets = RandomOffsets(robot, rng, 4.0);
  const std::vector<double> q = RandomReadings(robot, rng);
  const Rigid3d target = ForwardKinematics(robot, q, offsets);
  std::vector<double> start = q;
  for (double& value : start) value += 0.01;
  const StatusOr<std::vector<double>> refined = RefineInverseKinematics(robot, offsets, target, start);
  ASSERT_TRUE(refined.ok()) << refined.message();
  const Rigid3d T = ForwardKinematics(robot, *refined, offsets);
  EXPECT_LT(TranslationError(T, target), 1e-12);
  EXPECT_LT(RotationError(T, target), 1e-12);
}

}  // namespace
}  // namespace robocal
