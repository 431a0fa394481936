// Forward kinematics against poses written out by hand (paper eq. 5,
// NOTES.md "Kinematics"): T_{i-1}_i = Rz(theta) Tz(d) Tx(a) Rx(alpha) Ry(beta),
// with alpha and beta both non-zero so that the order Rx(alpha) Ry(beta) is
// pinned (Ry(beta) Rx(alpha) is a different rotation).
#include <cmath>
#include <vector>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "robocal/kinematics.h"
#include "robocal/rigid3.h"
#include "robocal/robot_model.h"

namespace robocal {
namespace {

// Eq. (5) multiplied out with explicit cosines and sines:
//   Rz(t) Tz(d) Tx(a) = [ct -st 0 a ct; st ct 0 a st; 0 0 1 d; 0 0 0 1],
//   Rx(al) Ry(be)     = [cb 0 sb; sa sb ca -sa cb; -ca sb sa ca cb],
// and their product.
Eigen::Matrix4d JointByHand(double theta, double d, double a, double alpha, double beta) {
  const double ct = std::cos(theta), st = std::sin(theta);
  const double ca = std::cos(alpha), sa = std::sin(alpha);
  const double cb = std::cos(beta), sb = std::sin(beta);
  Eigen::Matrix4d T;
  T << ct * cb - st * sa * sb, -st * ca, ct * sb + st * sa * cb, a * ct,  //
      st * cb + ct * sa * sb, ct * ca, st * sb - ct * sa * cb, a * st,    //
      -ca * sb, sa, ca * cb, d,                                           //
      0, 0, 0, 1;
  return T;
}

// The same with the two rotations swapped: Rz(t) Tz(d) Tx(a) Ry(be) Rx(al),
//   Ry(be) Rx(al) = [cb sb sa sb ca; 0 ca -sa; -sb cb sa cb ca].
Eigen::Matrix4d JointByHandSwapped(double theta, double d, double a, double alpha, double beta) {
  const double ct = std::cos(theta), st = std::sin(theta);
  const double ca = std::cos(alpha), sa = std::sin(alpha);
  const double cb = std::cos(beta), sb = std::sin(beta);
  Eigen::Matrix3d Rz, M;
  Rz << ct, -st, 0, st, ct, 0, 0, 0, 1;
  M << cb, sb * sa, sb * ca, 0, ca, -sa, -sb, cb * sa, cb * ca;
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = Rz * M;
  T.topRightCorner<3, 1>() = Eigen::Vector3d(a * ct, a * st, d);
  return T;
}

TEST(KinematicsByHand, OneJointWithAlphaAndBetaMatchesTheWrittenOutMatrix) {
  const double theta = 0.7, d = 0.12, a = -0.31, alpha = 0.4, beta = -0.25;
  const Eigen::Matrix4d expected = JointByHand(theta, d, a, alpha, beta);
  const Eigen::Matrix4d swapped = JointByHandSwapped(theta, d, a, alpha, beta);
  // The two orders are distinguishable at these angles...
  ASSERT_GT((expected - swapped).cwiseAbs().maxCoeff(), 0.05);
  // ...and the library uses Rx(alpha) Ry(beta).
  const Eigen::Matrix4d actual = DhhmJointTransform(theta, d, a, alpha, beta).Matrix();
  EXPECT_LT((actual - expected).cwiseAbs().maxCoeff(), 1e-15) << actual;
  EXPECT_GT((actual - swapped).cwiseAbs().maxCoeff(), 0.05);
  // The library's own building blocks in the other order differ too.
  const Eigen::Matrix4d other_order = (RotationZ(theta) * TranslationZ(d) * TranslationX(a) *
                                       RotationY(beta) * RotationX(alpha))
                                          .Matrix();
  EXPECT_LT((other_order - swapped).cwiseAbs().maxCoeff(), 1e-15);
  // The inverse of eq. (8) undoes the hand-computed matrix.
  const Eigen::Matrix4d inverse = DhhmJointTransformInverse(theta, d, a, alpha, beta).Matrix();
  EXPECT_LT((inverse * expected - Eigen::Matrix4d::Identity()).cwiseAbs().maxCoeff(), 1e-15);
}

// JointTransform adds the reading and the offsets (eqs. 9-13) before eq. (5):
// revolute theta = q + theta~ + Delta_theta, prismatic d = q + d~ + Delta_d.
TEST(KinematicsByHand, JointTransformAddsReadingNominalAndOffsets) {
  NominalJoint revolute;
  revolute.theta = 0.1;
  revolute.d = 0.2;
  revolute.a = 0.3;
  revolute.alpha = 0.5;
  revolute.beta = 0.15;
  const double offsets[5] = {0.01, -0.002, 0.003, -0.04, 0.06};
  const double q = -1.1;
  const Eigen::Matrix4d expected =
      JointByHand(q + 0.1 + 0.01, 0.2 - 0.002, 0.3 + 0.003, 0.5 - 0.04, 0.15 + 0.06);
  EXPECT_LT((JointTransform(revolute, q, offsets).Matrix() - expected).cwiseAbs().maxCoeff(), 1e-15);

  NominalJoint prismatic = revolute;
  prismatic.type = JointType::kPrismatic;
  const double slide = 0.25;
  const Eigen::Matrix4d expected_prismatic =
      JointByHand(0.1 + 0.01, slide + 0.2 - 0.002, 0.3 + 0.003, 0.5 - 0.04, 0.15 + 0.06);
  EXPECT_LT((JointTransform(prismatic, slide, offsets).Matrix() - expected_prismatic)
                .cwiseAbs()
                .maxCoeff(),
            1e-15);
  EXPECT_GT((JointTransform(revolute, q, offsets).Matrix() -
             JointByHandSwapped(q + 0.1 + 0.01, 0.2 - 0.002, 0.3 + 0.003, 0.5 - 0.04, 0.15 + 0.06))
                .cwiseAbs()
                .maxCoeff(),
            0.01);
}

// Eq. (6) for a two-joint chain (revolute, then prismatic), all five
// parameters non-zero in both joints: T_b_t = T_0_1 T_1_2.
TEST(KinematicsByHand, TwoJointChainIsTheProductOfTheWrittenOutMatrices) {
  RobotModel robot;
  robot.name = "two_joints";
  NominalJoint first;
  first.theta = 0.2;
  first.d = 0.4;
  first.a = 0.05;
  first.alpha = 1.2;
  first.beta = 0.3;
  NominalJoint second;
  second.type = JointType::kPrismatic;
  second.theta = -0.6;
  second.d = 0.1;
  second.a = -0.2;
  second.alpha = -0.7;
  second.beta = 0.45;
  robot.joints = {first, second};
  const std::vector<double> q = {0.9, 0.35};
  const std::vector<double> offsets = {0.002, 0.001, -0.003, 0.004, -0.005,
                                       -0.001, 0.002, 0.001, -0.002, 0.003};
  const Eigen::Matrix4d T01 = JointByHand(0.9 + 0.2 + 0.002, 0.4 + 0.001, 0.05 - 0.003,
                                          1.2 + 0.004, 0.3 - 0.005);
  const Eigen::Matrix4d T12 = JointByHand(-0.6 - 0.001, 0.35 + 0.1 + 0.002, -0.2 + 0.001,
                                          -0.7 - 0.002, 0.45 + 0.003);
  const Eigen::Matrix4d expected = T01 * T12;
  // Its translation written out: t = t_01 + R_01 t_12.
  const Eigen::Vector3d t = T01.topRightCorner<3, 1>() + T01.topLeftCorner<3, 3>() * T12.topRightCorner<3, 1>();
  EXPECT_LT((expected.topRightCorner<3, 1>() - t).norm(), 1e-15);

  const Eigen::Matrix4d actual = ForwardKinematics(robot, q, offsets).Matrix();
  EXPECT_LT((actual - expected).cwiseAbs().maxCoeff(), 1e-14) << actual;
  const Eigen::Matrix4d templated = ForwardKinematics<double>(robot, q.data(), offsets.data()).Matrix();
  EXPECT_LT((templated - expected).cwiseAbs().maxCoeff(), 1e-14);
  // With the rotations of both joints swapped the pose is far off.
  const Eigen::Matrix4d swapped =
      JointByHandSwapped(0.9 + 0.2 + 0.002, 0.4 + 0.001, 0.05 - 0.003, 1.2 + 0.004, 0.3 - 0.005) *
      JointByHandSwapped(-0.6 - 0.001, 0.35 + 0.1 + 0.002, -0.2 + 0.001, -0.7 - 0.002, 0.45 + 0.003);
  EXPECT_GT((actual - swapped).cwiseAbs().maxCoeff(), 0.01);
}

// The pose convention of eq. (1), R = Rx(alpha) Ry(beta) Rz(gamma), written out.
TEST(KinematicsByHand, PoseRotationIsRxRyRzWrittenOut) {
  const double al = 0.3, be = -0.8, ga = 1.9;
  const double ca = std::cos(al), sa = std::sin(al), cb = std::cos(be), sb = std::sin(be),
               cg = std::cos(ga), sg = std::sin(ga);
  Eigen::Matrix3d expected;
  expected << cb * cg, -cb * sg, sb,                                 //
      sa * sb * cg + ca * sg, -sa * sb * sg + ca * cg, -sa * cb,     //
      -ca * sb * cg + sa * sg, ca * sb * sg + sa * cg, ca * cb;
  Pose6d pose;
  pose << 0.1, -0.2, 0.3, al, be, ga;
  const Rigid3d rigid = RigidFromPose(pose);
  EXPECT_LT((rigid.rotation - expected).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((rigid.translation - Eigen::Vector3d(0.1, -0.2, 0.3)).norm(), 1e-15);
}

}  // namespace
}  // namespace robocal
