// Which kinematic offsets the adjustment estimates (paper Sections 3.2, 3.3;
// docs/kinematics.md "Parameter selection").
//
// A mask over the 5 * n offsets (layout of robot_model.h, theta d a alpha beta
// per joint). The default is decided from the nominal model only:
//  1. DHHM d/beta choice (after eq. 5): joint i with nominally parallel axes
//     i and i+1 (|sin alpha~_i| < kParallelAxesTolerance) estimates beta_i and
//     keeps d_i fixed; otherwise it estimates d_i and keeps beta_i fixed.
//  2. Degeneracies with the poses (Section 3.3): Delta_theta_1, Delta_d_1 and
//     every offset of the last joint are fixed (absorbed by the world-base and
//     hand-eye poses).
//  3. Identifiability check: the remaining candidates are taken in chain order
//     (joint 1..n; theta, d, a, alpha, beta) and one is kept only if its
//     column of the pose Jacobian (over deterministic random configurations,
//     with the 12 world-base and hand-eye pose columns) is linearly
//     independent of the pose columns and of the kept ones. For arms of
//     revolute joints only this keeps every candidate of 1.-2.; a prismatic
//     joint, whose axis position is not observable (only its direction),
//     loses two more (e.g. Delta_a_1 and Delta_d_2 for a linear track as
//     joint 1).
// The result is minimal and complete: 12 + #estimated = 4r + 2p + 6.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "robocal/robot_model.h"
#include "robocal/status.h"

namespace robocal {

// |sin alpha~| below this: axes i and i+1 are nominally parallel. Designs use
// exactly 0 or +-90 deg; the margin (about 2.9 deg) keeps the decision stable
// for nominal models that carry small true deviations (e.g. datasets written
// with --fixed-at truth), far from where d_i becomes ill-conditioned.
constexpr double kParallelAxesTolerance = 0.05;

// 4r + 2p + 6: independent kinematic plus pose parameters (Schroeer et al. 1997).
int MinimalParameterCount(const RobotModel& robot);

// True where joint i (0-based) is nominally parallel to the next axis.
bool NominallyParallelAxes(const NominalJoint& joint);

// The default mask (rules 1-3 above).
std::vector<bool> DefaultEstimatedOffsets(const RobotModel& robot);

// Number of true entries.
int CountEstimated(const std::vector<bool>& estimated);

// "joint<i>.<theta|d|a|alpha|beta>" of offsets[index], i from 1.
std::string OffsetName(int index);

// Index into the offsets of a name such as "joint3.alpha". Errors name the
// parameter and what was expected (an existing joint, a known parameter).
StatusOr<int> OffsetIndexFromName(const RobotModel& robot, const std::string& name);

// True for names written for the joint kind: "joint<digits>..." (by
// ParameterNamePrefix, parameter_name.h), well formed or not.
bool IsJointParameterName(const std::string& name);

// The pose Jacobian behind rule 3, at the nominal model (all parameters 0):
// for each configuration q_k six rows d e_k / d(xi_b, xi_t, Delta) of the
// body-frame error
//   E_k = T_b_t(q_k, 0)^-1 * RigidFromPose(xi_b) * T_b_t(q_k, Delta) * RigidFromPose(xi_t),
//   e_k = (translation of E_k, (R32 - R23, R13 - R31, R21 - R12) / 2 of E_k),
// i.e. a world-base-side pose xi_b (6), a hand-eye-side pose xi_t (6), then
// the 5n offsets (eqs. 1, 6, 9-13). By ceres::Jet.
Eigen::MatrixXd PoseOffsetJacobian(const RobotModel& robot,
                                   const std::vector<std::vector<double>>& configurations);

// Rank of [12 pose columns | columns of the estimated offsets] of the pose
// Jacobian at the nominal model over `num_configurations` configurations
// (seeded, deterministic). Full rank = 12 + CountEstimated(estimated).
int PoseJacobianRank(const RobotModel& robot, const std::vector<bool>& estimated,
                     int num_configurations = 12);

}  // namespace robocal
