// Derivatives of the DHHM forward kinematics (paper eqs. 5-6) with respect to
// the joint readings, for inverse kinematics (docs/kinematics.md).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "robocal/rigid3.h"
#include "robocal/robot_model.h"

namespace robocal {

// Geometric Jacobian of T_b_t(q) in base coordinates, 6 x n:
//   rows 0-2: d p_b_t / dq_i   (velocity of the tool origin)
//   rows 3-5: omega_b / dq_i   (angular velocity, dR_b_t = [omega]x R_b_t).
// Joint i moves about / along z of frame i-1 (the R_z / T_z at the start of
// T_{i-1}_{i}, eq. 5), so with z = z_{i-1}, o = p_{i-1} in base coordinates:
//   revolute:  (z x (p_t - o), z)        prismatic: (z, 0).
// `offsets` may be empty (= all zero). Optionally returns T_b_t.
Eigen::Matrix<double, 6, Eigen::Dynamic> JointJacobian(const RobotModel& robot,
                                                       const std::vector<double>& readings,
                                                       const std::vector<double>& offsets,
                                                       Rigid3d* T_b_t = nullptr);

// Rotation vector omega (axis * angle, angle in [0, pi]) with R = exp([omega]x),
// accurate for tiny angles.
Eigen::Vector3d RotationVector(const Eigen::Matrix3d& rotation);

}  // namespace robocal
