#include "robocal/kinematics.h"

#include <random>

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include "kinematics_test_util.h"
#include "robocal/kinematics_jacobian.h"

namespace robocal {
namespace {

using kinematics_test::LoadTestRobot;
using kinematics_test::RandomOffsets;
using kinematics_test::RandomReadings;

TEST(KinematicsTest, JointTransformTimesInverseIsIdentity) {  // eqs. (5) and (8)
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), length(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const double theta = angle(rng), d = length(rng), a = length(rng), alpha = angle(rng),
                 beta = angle(rng);
    const Rigid3d forward = DhhmJointTransform(theta, d, a, alpha, beta);
    const Rigid3d inverse = DhhmJointTransformInverse(theta, d, a, alpha, beta);
    EXPECT_LT(((forward * inverse).Matrix() - Eigen::Matrix4d::Identity()).norm(), 1e-14);
    EXPECT_LT(((inverse * forward).Matrix() - Eigen::Matrix4d::Identity()).norm(), 1e-14);
    EXPECT_LT((inverse.Matrix() - forward.Inverse().Matrix()).norm(), 1e-14);
  }
}

// UR5e at zero joints, chained by hand: frame 1 at (0, 0, d1) with
// R = R_x(90 deg); a2, a3 along x; d4 along z1 = -y; R_x(90) twice gives
// z4 = -z, so d5 goes down; R_x(-90) makes z5 = -y, along which d6 goes:
//   t = (a2 + a3, -(d4 + d6), d1 - d5),  R = R_x(90 deg).
TEST(KinematicsTest, Ur5eAtZeroMatchesHandComputedPose) {
  const RobotModel robot = LoadTestRobot("ur5e");
  const Rigid3d T_b_t = ForwardKinematics(robot, std::vector<double>(6, 0.0));
  const Eigen::Vector3d expected_t(-0.425 - 0.3922, -(0.1333 + 0.0996), 0.1625 - 0.0997);
  Eigen::Matrix3d expected_r;
  expected_r << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  EXPECT_LT((T_b_t.translation - expected_t).norm(), 1e-15);
  EXPECT_LT((T_b_t.rotation - expected_r).norm(), 1e-15);
}

TEST(KinematicsTest, VectorOverloadChecksSizesAndTreatsEmptyOffsetsAsZero) {
  const RobotModel robot = LoadTestRobot("ur5e");
  std::mt19937 rng(3);
  const std::vector<double> q = RandomReadings(robot, rng);
  const Rigid3d nominal = ForwardKinematics(robot, q);
  const Rigid3d zero = ForwardKinematics(robot, q, std::vector<double>(30, 0.0));
  EXPECT_LT((nominal.Matrix() - zero.Matrix()).norm(), 1e-15);
  EXPECT_THROW(ForwardKinematics(robot, std::vector<double>(5, 0.0)), std::logic_error);
  EXPECT_THROW(ForwardKinematics(robot, q, std::vector<double>(29, 0.0)), std::logic_error);
}

// d T_b_t / d offsets through ceres::Jet against central differences.
TEST(KinematicsTest, OffsetJacobianByJetMatchesCentralDifferences) {
  constexpr int kOffsets = kParametersPerJoint * kMaxJoints;
  using Jet = ceres::Jet<double, kOffsets>;
  for (const std::string name : {"ur5e", "ur5e_on_linear_track"}) {
    const RobotModel robot = LoadTestRobot(name);
    const int n = kParametersPerJoint * robot.NumJoints();
    std::mt19937 rng(17);
    for (int trial = 0; trial < 10; ++trial) {
      const std::vector<double> q = RandomReadings(robot, rng);
      const std::vector<double> offsets = RandomOffsets(robot, rng, 10.0);
      std::vector<Jet> jets;
      for (int k = 0; k < n; ++k) jets.emplace_back(offsets[static_cast<size_t>(k)], k);
      const Eigen::Matrix<Jet, 4, 4> T = ForwardKinematics<Jet>(robot, q.data(), jets.data()).Matrix();
      const double h = 1e-6;
      for (int k = 0; k < n; ++k) {
        std::vector<double> plus = offsets, minus = offsets;
        plus[static_cast<size_t>(k)] += h;
        minus[static_cast<size_t>(k)] -= h;
        const Eigen::Matrix4d numeric =
            (ForwardKinematics(robot, q, plus).Matrix() - ForwardKinematics(robot, q, minus).Matrix()) /
            (2.0 * h);
        for (int r = 0; r < 3; ++r) {
          for (int c = 0; c < 4; ++c) {
            const double analytic = T(r, c).v(k);
            EXPECT_NEAR(analytic, numeric(r, c), 1e-6 * std::max(1.0, std::abs(numeric(r, c))))
                << name << " trial " << trial << " offset " << k << " entry " << r << "," << c;
          }
        }
      }
    }
  }
}

// Geometric joint Jacobian against central differences of T_b_t(q).
TEST(KinematicsTest, JointJacobianMatchesCentralDifferences) {
  for (const std::string name : {"ur3e", "ur5e_on_linear_track"}) {
    const RobotModel robot = LoadTestRobot(name);
    std::mt19937 rng(23);
    for (int trial = 0; trial < 20; ++trial) {
      const std::vector<double> q = RandomReadings(robot, rng);
      const std::vector<double> offsets = RandomOffsets(robot, rng, 10.0);
      const Eigen::Matrix<double, 6, Eigen::Dynamic> J = JointJacobian(robot, q, offsets);
      const double h = 1e-6;
      for (int i = 0; i < robot.NumJoints(); ++i) {
        std::vector<double> plus = q, minus = q;
        plus[static_cast<size_t>(i)] += h;
        minus[static_cast<size_t>(i)] -= h;
        const Rigid3d Tp = ForwardKinematics(robot, plus, offsets);
        const Rigid3d Tm = ForwardKinematics(robot, minus, offsets);
        Eigen::Matrix<double, 6, 1> numeric;
        numeric.head<3>() = (Tp.translation - Tm.translation) / (2.0 * h);
        numeric.tail<3>() = RotationVector(Tp.rotation * Tm.rotation.transpose()) / (2.0 * h);
        EXPECT_LT((J.col(i) - numeric).norm(), 1e-6 * std::max(1.0, numeric.norm()))
            << name << " trial " << trial << " joint " << i + 1;
      }
    }
  }
}

TEST(KinematicsTest, PrismaticJointMovesAlongZOfThePreviousFrame) {
  const RobotModel robot = LoadTestRobot("ur5e_on_linear_track");
  ASSERT_EQ(robot.joints[0].type, JointType::kPrismatic);
  std::mt19937 rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<double> q = RandomReadings(robot, rng);
    const Rigid3d before = ForwardKinematics(robot, q);
    q[0] += 0.3;
    const Rigid3d after = ForwardKinematics(robot, q);
    // Frame 0 is the base: the tool moves by 0.3 m along the base z axis.
    EXPECT_LT((after.translation - before.translation - Eigen::Vector3d(0, 0, 0.3)).norm(), 1e-14);
    EXPECT_LT((after.rotation - before.rotation).norm(), 1e-15);
  }
}

TEST(KinematicsTest, RotationVectorInvertsAngleAxis) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (const double angle : {1e-12, 1e-6, 0.3, 2.0, M_PI - 1e-6}) {
    Eigen::Vector3d axis(unit(rng), unit(rng), unit(rng));
    axis.normalize();
    const Eigen::Matrix3d R = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
    EXPECT_LT((RotationVector(R) - angle * axis).norm(), 1e-9 * std::max(angle, 1e-3)) << angle;
  }
}

}  // namespace
}  // namespace robocal
