#include "robocal/model_inverse_kinematics.h"

#include <cmath>

namespace robocal {
namespace {

// Snaps `*nominal` to 0 when within kSnapLength; returns the removed part.
double SnapLength(double* nominal) {
  if (std::abs(*nominal) >= kSnapLength) return 0.0;
  const double removed = *nominal;
  *nominal = 0.0;
  return removed;
}

// Snaps `*nominal` to the nearest multiple of pi/2 when within kSnapAngle.
double SnapAngle(double* nominal) {
  const double target = std::round(*nominal / (M_PI / 2.0)) * (M_PI / 2.0);
  if (std::abs(*nominal - target) >= kSnapAngle) return 0.0;
  const double removed = *nominal - target;
  *nominal = target;
  return removed;
}

}  // namespace

RobotModel SnapToSkeleton(const RobotModel& robot, std::vector<double>* offsets) {
  ROBOCAL_CHECK(offsets != nullptr, "null offsets");
  const size_t size = static_cast<size_t>(kParametersPerJoint * robot.NumJoints());
  if (offsets->empty()) offsets->assign(size, 0.0);
  ROBOCAL_CHECK(offsets->size() == size, "offsets has " << offsets->size() << " entries");
  RobotModel skeleton = robot;
  for (int i = 0; i < robot.NumJoints(); ++i) {
    NominalJoint& joint = skeleton.joints[i];
    double* delta = offsets->data() + kParametersPerJoint * i;
    delta[kJointTheta] += SnapAngle(&joint.theta);
    delta[kJointD] += SnapLength(&joint.d);
    delta[kJointA] += SnapLength(&joint.a);
    delta[kJointAlpha] += SnapAngle(&joint.alpha);
    delta[kJointBeta] += SnapAngle(&joint.beta);
  }
  return skeleton;
}

StatusOr<std::vector<double>> SolveModelInverseKinematics(const RobotModel& robot,
                                                          const std::vector<double>& offsets,
                                                          const Rigid3d& T_b_t_target,
                                                          const std::vector<double>& seed) {
  std::vector<double> skeleton_offsets = offsets;
  const RobotModel skeleton = SnapToSkeleton(robot, &skeleton_offsets);
  return SolveInverseKinematics(skeleton, skeleton_offsets, T_b_t_target, seed);
}

std::vector<double> RandomJointSeed(const RobotModel& robot, std::mt19937_64* rng) {
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  std::vector<double> seed;
  for (const NominalJoint& joint : robot.joints) {
    seed.push_back(joint.type == JointType::kRevolute ? angle(*rng) : 0.0);
  }
  return seed;
}

}  // namespace robocal
