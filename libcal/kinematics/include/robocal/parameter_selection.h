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
//  3. Identifiability (QR with column pivoting): the candidates of 1.-2. are
//     projected orthogonal to the 12 world-base and hand-eye pose columns of
//     the nominal pose Jacobian (PoseOffsetJacobian over deterministic random
//     configurations, columns scaled to length 1) and factored by QR with
//     column pivoting; when they are independent and as many as a minimal set
//     needs, the paper's rules cover the geometry and give the set. Otherwise
//     (a prismatic joint, a SCARA's parallel axes) the pivots above the
//     tolerance are estimated and the others dropped, and if the rules left
//     out identifiable offsets the QR adds them from the rest. The decision is
//     made on the design model (angles within kParallelAxesTolerance of a
//     multiple of 90 deg snapped to it). For arms of revolute joints (the URs)
//     1.-2. already give the minimal set; a linear track as joint 1 loses
//     Delta_a_1 and Delta_d_2.
// The result is minimal and complete: rank [poses | estimated] = rank [poses | all
// offsets] = pose rank + #estimated; for a general arm 12 + #estimated = 4r + 2p + 6.
#pragma once

#include <string>
#include <utility>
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

// The default mask and how it was decided.
struct ParameterSelection {
  std::vector<bool> estimated;  // 5n entries
  // Rank of the 12 pose columns: 12, or less when the robot's motions leave a
  // pose combination undetermined (a SCARA: tz of the tool side and of the
  // base side); `pose_null_space` then names its components.
  int pose_rank = 12;
  std::vector<std::string> pose_null_space;
  // Offsets identifiable beside the poses: rank [poses | all offsets] -
  // pose_rank; 4r + 2p + 6 - 12 for a general arm.
  int minimal_count = 0;
  int rule_candidates = 0;      // offsets left by rules 1-2
  bool by_rules = false;        // rules 1-2 gave a minimal set (the paper's selection)
  std::vector<std::pair<int, double>> dropped;  // candidates dropped by the QR, with |R_kk|
  std::vector<int> added;                       // non-candidates the QR added
};
ParameterSelection SelectEstimatedOffsets(const RobotModel& robot);

// SelectEstimatedOffsets(robot).estimated.
std::vector<bool> DefaultEstimatedOffsets(const RobotModel& robot);

// One line: how many, by which rule, what was dropped, the estimated names.
std::string ParameterSelectionReport(const RobotModel& robot, const ParameterSelection& selection);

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
