#include "robocal/rigid3.h"

#include <algorithm>

namespace robocal {

Pose6d PoseFromRigid(const Rigid3d& rigid) {
  const Eigen::Matrix3d& r = rigid.rotation;
  Pose6d pose;
  pose.head<3>() = rigid.translation;
  const double sin_beta = std::clamp(r(0, 2), -1.0, 1.0);
  const double beta = std::asin(sin_beta);
  double alpha, gamma;
  if (std::abs(sin_beta) < 1.0 - 1e-12) {
    alpha = std::atan2(-r(1, 2), r(2, 2));
    gamma = std::atan2(-r(0, 1), r(0, 0));
  } else {
    // Gimbal lock: only alpha +/- gamma is defined; put it all into gamma.
    alpha = 0.0;
    gamma = std::atan2(r(1, 0), r(1, 1));
  }
  pose(kPoseAlpha) = alpha;
  pose(kPoseBeta) = beta;
  pose(kPoseGamma) = gamma;
  return pose;
}

double WrapAngle(double angle) {
  double wrapped = std::remainder(angle, 2.0 * M_PI);
  if (wrapped <= -M_PI) wrapped += 2.0 * M_PI;
  return wrapped;
}

double RotationAngleBetween(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  const Eigen::AngleAxisd delta(a.transpose() * b);
  return std::abs(delta.angle());
}

}  // namespace robocal
