// The pose chain of one capture with its effect hooks, the one place the
// cost functions of every observation kind compose it (reprojection_cost.cc
// for images, scan_plane_cost.cc for scans):
//
//   T_s_w  = T_s_t(e_s) * T_t_b(q', Delta') * T_b_w(e_b)       (eqs. 19, 28;
//            SensorFromWorld in rigid3.h)
//   q'     = q + sum_e delta_e(q; p_e)                         joint space
//   Delta' = Delta + sum_e delta_e(q, t; p_e)                  kinematic parameters
//
// In hand-eye-only mode T_t_b = (T_b_t)^-1 is the given flange pose and the
// chain has no effects. The Jet version carries d(R, t) / d(e_s, e_b, Delta')
// in the slots of pose_jets.h. Since theta_i = q_i + ... + Delta_theta_i
// (revolute; d_i for prismatic, eqs. 9-10), d r / d q'_i = d r / d
// Delta_theta_i, so for a residual r with d r / d slots:
//   joint space:           d r / d p_e = sum_i d r / d q'_i * d q'_i / d p_e
//   kinematic parameters:  d r / d p_e = sum_c d r / d Delta'_c * d Delta'_c / d p_e
// (EffectJacobian). Target-space and sensor-space effects act outside the
// chain; the chain keeps them (Effects()) for the cost that applies them.
//
// Parameter blocks: parameters[0] hand_eye, [1] world_base, [2] offsets
// (kinematic mode); effect e's block is effect_parameters[e].
#pragma once

#include <vector>

#include <Eigen/Core>

#include "pose_jets.h"
#include "robocal/parameter_blocks.h"
#include "robocal/reprojection_cost.h"
#include "robocal/rigid3.h"
#include "robocal/robot_model.h"

namespace robocal::cost_internal {

class PoseChain {
 public:
  // Kinematic mode: T_b_t = ForwardKinematics(robot, q', Delta'). `robot` is
  // not owned and must outlive the chain.
  PoseChain(const RobotModel* robot, std::vector<double> joints);
  // Hand-eye-only mode: the flange pose T_b_t is given.
  explicit PoseChain(const Rigid3d& T_b_t);

  // One effect with exactly one hook; joint-space and kinematic-parameter
  // hooks need kinematic mode.
  void AddEffect(const EffectHooks& effect);
  void SetContext(int station, int capture, double time_s);

  bool HasOffsets() const { return robot_ != nullptr; }
  int NumOffsets() const { return HasOffsets() ? kParametersPerJoint * robot_->NumJoints() : 0; }
  const std::vector<EffectHooks>& Effects() const { return effects_; }
  bool HasTargetEffect() const { return has_target_effect_; }
  bool HasPixelEffect() const { return has_pixel_effect_; }
  EffectContext Context() const;

  // T_s_w in doubles.
  Rigid3d SensorFromWorld(double const* const* parameters,
                          double const* const* effect_parameters) const;

  // d q' / d p_e (n x size) and d Delta' / d p_e (5 n x size), row-major,
  // per effect (empty for the others).
  struct EffectDerivatives {
    std::vector<std::vector<double>> d_joints;
    std::vector<std::vector<double>> d_offsets;
  };
  // T_s_w with Jets over the pose and offset slots, at q' and Delta'.
  Rigid3<PoseJet> SensorFromWorldJet(double const* const* parameters,
                                     double const* const* effect_parameters,
                                     EffectDerivatives* derivatives) const;

  // d r / d p_e of a joint-space or kinematic-parameter effect e from d r /
  // d slots (Rows x kPoseJetSize), into `d_effect` (Rows x size).
  template <int Rows>
  void EffectJacobian(size_t e, const EffectDerivatives& derivatives,
                      const Eigen::Matrix<double, Rows, kPoseJetSize>& d_slots,
                      Eigen::Map<Eigen::Matrix<double, Rows, Eigen::Dynamic, Eigen::RowMajor>>*
                          d_effect) const;

 private:
  // Delta' and q' (their d / d p_e per effect when the pointer is given).
  std::vector<double> EffectiveOffsets(double const* const* parameters,
                                       double const* const* effect_parameters,
                                       std::vector<std::vector<double>>* d_offsets) const;
  std::vector<double> EffectiveJoints(double const* const* effect_parameters,
                                      std::vector<std::vector<double>>* d_joints) const;

  const RobotModel* robot_ = nullptr;  // null in hand-eye-only mode
  std::vector<double> joints_;
  Rigid3d T_b_t_fixed_;
  std::vector<int> joint_slot_;  // the theta (revolute) or d (prismatic) offset slot per joint
  std::vector<EffectHooks> effects_;
  bool has_joint_effect_ = false, has_kinematic_effect_ = false;
  bool has_target_effect_ = false, has_pixel_effect_ = false;
  int station_ = 0, capture_ = 0;
  double time_s_ = 0.0;
};

template <int Rows>
void PoseChain::EffectJacobian(
    size_t e, const EffectDerivatives& derivatives,
    const Eigen::Matrix<double, Rows, kPoseJetSize>& d_slots,
    Eigen::Map<Eigen::Matrix<double, Rows, Eigen::Dynamic, Eigen::RowMajor>>* d_effect) const {
  const int size = effects_[e].size;
  d_effect->setZero();
  if (effects_[e].joint != nullptr) {
    const std::vector<double>& d_q = derivatives.d_joints[e];
    for (size_t i = 0; i < joint_slot_.size(); ++i) {
      for (int c = 0; c < size; ++c) {
        d_effect->col(c) += d_slots.col(joint_slot_[i]) * d_q[i * static_cast<size_t>(size) + static_cast<size_t>(c)];
      }
    }
  } else if (effects_[e].kinematic != nullptr) {
    const std::vector<double>& d_offsets = derivatives.d_offsets[e];
    for (int c = 0; c < NumOffsets(); ++c) {
      for (int col = 0; col < size; ++col) {
        const double factor = d_offsets[static_cast<size_t>(c * size + col)];
        if (factor != 0.0) d_effect->col(col) += d_slots.col(kOffsetSlot + c) * factor;
      }
    }
  }
}

}  // namespace robocal::cost_internal
