#include "robocal/kinematics_jacobian.h"

#include <cmath>

#include <Eigen/Geometry>

#include "robocal/kinematics.h"

namespace robocal {

Eigen::Matrix<double, 6, Eigen::Dynamic> JointJacobian(const RobotModel& robot,
                                                       const std::vector<double>& readings,
                                                       const std::vector<double>& offsets,
                                                       Rigid3d* T_b_t) {
  const int n = robot.NumJoints();
  ROBOCAL_CHECK(static_cast<int>(readings.size()) == n,
                "expected " << n << " joint readings, got " << readings.size());
  ROBOCAL_CHECK(offsets.empty() || static_cast<int>(offsets.size()) == kParametersPerJoint * n,
                "expected " << kParametersPerJoint * n << " offsets, got " << offsets.size());
  const std::vector<double> zero(static_cast<size_t>(kParametersPerJoint * n), 0.0);
  const double* delta = offsets.empty() ? zero.data() : offsets.data();

  // Frames T_b_{i-1} for i = 1..n, then T_b_t = T_b_n.
  std::vector<Rigid3d> T_b_previous(static_cast<size_t>(n));
  Rigid3d T_b_i = Rigid3d::Identity();
  for (int i = 0; i < n; ++i) {
    T_b_previous[static_cast<size_t>(i)] = T_b_i;
    T_b_i = T_b_i * JointTransform(robot.joints[static_cast<size_t>(i)], readings[static_cast<size_t>(i)],
                                   delta + kParametersPerJoint * i);
  }
  Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian(6, n);
  for (int i = 0; i < n; ++i) {
    const Rigid3d& frame = T_b_previous[static_cast<size_t>(i)];
    const Eigen::Vector3d z = frame.rotation.col(2);
    if (robot.joints[static_cast<size_t>(i)].type == JointType::kRevolute) {
      jacobian.col(i) << z.cross(T_b_i.translation - frame.translation), z;
    } else {
      jacobian.col(i) << z, Eigen::Vector3d::Zero();
    }
  }
  if (T_b_t != nullptr) *T_b_t = T_b_i;
  return jacobian;
}

Eigen::Vector3d RotationVector(const Eigen::Matrix3d& rotation) {
  Eigen::Quaterniond q(rotation);
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const Eigen::Vector3d v = q.vec();
  const double sin_half = v.norm();
  if (sin_half < 1e-300) return 2.0 * v;
  const double angle = 2.0 * std::atan2(sin_half, q.w());
  return v * (angle / sin_half);
}

}  // namespace robocal
