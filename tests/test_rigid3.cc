#include "robocal/rigid3.h"

#include <random>

#include <gtest/gtest.h>

namespace robocal {
namespace {

Pose6d RandomPose(std::mt19937& rng) {
  std::uniform_real_distribution<double> t(-1.0, 1.0), a(-M_PI, M_PI), b(-1.5, 1.5);
  Pose6d p;
  p << t(rng), t(rng), t(rng), a(rng), b(rng), a(rng);
  return p;
}

TEST(Rigid3, PoseRoundTrip) {
  std::mt19937 rng(42);
  for (int trial = 0; trial < 1000; ++trial) {
    const Pose6d pose = RandomPose(rng);
    const Pose6d back = PoseFromRigid(RigidFromPose(pose));
    EXPECT_LT((back - pose).norm(), 1e-9) << "trial " << trial;
  }
}

TEST(Rigid3, EulerOrderIsXYZ) {
  Pose6d pose;
  pose << 0, 0, 0, 0.1, 0.2, 0.3;
  const Eigen::Matrix3d expected = (Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()) *
                                    Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()) *
                                    Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()))
                                       .toRotationMatrix();
  EXPECT_LT((RigidFromPose(pose).rotation - expected).norm(), 1e-14);
}

TEST(Rigid3, InverseComposesToIdentity) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 100; ++trial) {
    const Rigid3d T = RigidFromPose(RandomPose(rng));
    const Rigid3d I = T * T.Inverse();
    EXPECT_LT((I.Matrix() - Eigen::Matrix4d::Identity()).norm(), 1e-12);
  }
}

TEST(Rigid3, GimbalLockKeepsRotation) {
  Pose6d pose;
  pose << 0.1, 0.2, 0.3, 0.4, M_PI / 2, -0.7;
  const Rigid3d T = RigidFromPose(pose);
  const Rigid3d back = RigidFromPose(PoseFromRigid(T));
  EXPECT_LT((back.Matrix() - T.Matrix()).norm(), 1e-9);
}

TEST(Rigid3, WrapAngleMapsIntoHalfOpenInterval) {
  EXPECT_DOUBLE_EQ(WrapAngle(M_PI), M_PI);
  EXPECT_DOUBLE_EQ(WrapAngle(-M_PI), M_PI);
  EXPECT_NEAR(WrapAngle(3 * M_PI + 0.25), -M_PI + 0.25, 1e-12);
  EXPECT_NEAR(WrapAngle(-7.0), -7.0 + 2 * M_PI, 1e-12);
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> angle(-50.0, 50.0);
  for (int trial = 0; trial < 1000; ++trial) {
    const double a = angle(rng), w = WrapAngle(a);
    EXPECT_GT(w, -M_PI);
    EXPECT_LE(w, M_PI);
    EXPECT_NEAR(std::remainder(a - w, 2 * M_PI), 0.0, 1e-12);
  }
}

TEST(Rigid3, RotationAngleBetweenIsTheRelativeAngle) {
  std::mt19937 rng(19);
  for (int trial = 0; trial < 100; ++trial) {
    const Rigid3d T = RigidFromPose(RandomPose(rng));
    for (const double angle : {0.0, 1e-4, 0.5, 3.0}) {
      const Eigen::Matrix3d turned =
          T.rotation * Eigen::AngleAxisd(angle, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
      EXPECT_NEAR(RotationAngleBetween(T.rotation, turned), angle, 1e-9);
      EXPECT_NEAR(RotationAngleBetween(turned, T.rotation), angle, 1e-9);
    }
  }
}

// Elementary rotations and translations compose as the matrices of eqs. (3)-(5).
TEST(Rigid3, ElementaryTransformsMatchAngleAxis) {
  const double angle = 0.7;
  const Eigen::Vector3d axes[3] = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                                   Eigen::Vector3d::UnitZ()};
  const Rigid3d rotations[3] = {RotationX(angle), RotationY(angle), RotationZ(angle)};
  for (int k = 0; k < 3; ++k) {
    EXPECT_LT((rotations[k].rotation - Eigen::AngleAxisd(angle, axes[k]).toRotationMatrix()).norm(),
              1e-15);
    EXPECT_EQ(rotations[k].translation, Eigen::Vector3d::Zero());
  }
  EXPECT_EQ((TranslationX(0.5) * TranslationZ(0.25)).translation, Eigen::Vector3d(0.5, 0, 0.25));
}

}  // namespace
}  // namespace robocal
