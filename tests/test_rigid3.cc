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

}  // namespace
}  // namespace robocal
