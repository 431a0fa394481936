// DHHM forward kinematics (paper Section 3.2, eqs. 5-13).
//
// Joint readings are SI: rad for revolute joints, m for prismatic joints.
// They are the model's joint angles q; for a robot with coupled joints the
// controller's readings r become q = C r + q0 first (joint_coupling.h).
// Offsets are laid out as in robot_model.h (five per joint).
#pragma once

#include "robocal/rigid3.h"
#include "robocal/robot_model.h"
#include "robocal/status.h"

namespace robocal {

// Paper eq. (5), the DHHM joint transform from frame i to frame i-1:
//   T_{i-1}_{i} = R_z(theta_i) T_z(d_i) T_x(a_i) R_x(alpha_i) R_y(beta_i).
template <typename T>
Rigid3<T> DhhmJointTransform(const T& theta, const T& d, const T& a, const T& alpha,
                             const T& beta) {
  return RotationZ(theta) * TranslationZ(d) * TranslationX(a) * RotationX(alpha) *
         RotationY(beta);
}

// Paper eq. (8), the inverse joint transform from frame i-1 to frame i:
//   T_{i}_{i-1} = R_y(-beta_i) R_x(-alpha_i) T_x(-a_i) T_z(-d_i) R_z(-theta_i).
template <typename T>
Rigid3<T> DhhmJointTransformInverse(const T& theta, const T& d, const T& a, const T& alpha,
                                    const T& beta) {
  return RotationY(T(-beta)) * RotationX(T(-alpha)) * TranslationX(T(-a)) *
         TranslationZ(T(-d)) * RotationZ(T(-theta));
}

// Eqs. (9)-(13) with the joint reading q_i:
//   revolute:  theta_i = q_i + theta~_i + Delta_theta_i,  d_i = d~_i + Delta_d_i
//   prismatic: theta_i = theta~_i + Delta_theta_i,        d_i = q_i + d~_i + Delta_d_i
//   a_i = a~_i + Delta_a_i, alpha_i = alpha~_i + Delta_alpha_i, beta_i = beta~_i + Delta_beta_i.
template <typename T>
Rigid3<T> JointTransform(const NominalJoint& joint, double reading, const T* offsets) {
  const bool revolute = joint.type == JointType::kRevolute;
  const T theta = T(joint.theta + (revolute ? reading : 0.0)) + offsets[kJointTheta];
  const T d = T(joint.d + (revolute ? 0.0 : reading)) + offsets[kJointD];
  const T a = T(joint.a) + offsets[kJointA];
  const T alpha = T(joint.alpha) + offsets[kJointAlpha];
  const T beta = T(joint.beta) + offsets[kJointBeta];
  return DhhmJointTransform(theta, d, a, alpha, beta);
}

// Paper eq. (6): T_b_t = T_0_1 * T_1_2 * ... * T_{n-1}_{n}.
// `readings` has NumJoints() entries, `offsets` kParametersPerJoint * NumJoints().
template <typename T>
Rigid3<T> ForwardKinematics(const RobotModel& robot, const double* readings, const T* offsets) {
  Rigid3<T> T_b_t = Rigid3<T>::Identity();
  for (int i = 0; i < robot.NumJoints(); ++i) {
    T_b_t = T_b_t * JointTransform(robot.joints[i], readings[i], offsets + kParametersPerJoint * i);
  }
  return T_b_t;
}

// Convenience for double offsets given as a vector (empty = all zero).
Rigid3d ForwardKinematics(const RobotModel& robot, const std::vector<double>& readings,
                          const std::vector<double>& offsets = {});

}  // namespace robocal
