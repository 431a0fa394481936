#include "pose_chain.h"

#include "robocal/kinematics.h"
#include "robocal/status.h"

namespace robocal::cost_internal {

PoseChain::PoseChain(const RobotModel* robot, std::vector<double> joints)
    : robot_(robot), joints_(std::move(joints)) {
  CheckKinematicInputs(robot_, joints_);
  for (int i = 0; i < robot_->NumJoints(); ++i) {
    const bool revolute = robot_->joints[static_cast<size_t>(i)].type == JointType::kRevolute;
    joint_slot_.push_back(kOffsetSlot + kParametersPerJoint * i +
                          (revolute ? kJointTheta : kJointD));
  }
}

PoseChain::PoseChain(const Rigid3d& T_b_t) : T_b_t_fixed_(T_b_t) {}

void PoseChain::AddEffect(const EffectHooks& effect) {
  const int hooks = (effect.joint != nullptr) + (effect.target != nullptr) +
                    (effect.pixel != nullptr) + (effect.kinematic != nullptr);
  ROBOCAL_CHECK(hooks == 1, "an effect has exactly one hook, got " << hooks);
  ROBOCAL_CHECK(effect.size > 0, "effect block of size " << effect.size);
  ROBOCAL_CHECK(!effect.OnChain() || HasOffsets(),
                "joint-space and kinematic-parameter effects need joint readings (kinematic mode)");
  effects_.push_back(effect);
  has_joint_effect_ |= effect.joint != nullptr;
  has_kinematic_effect_ |= effect.kinematic != nullptr;
  has_target_effect_ |= effect.target != nullptr;
  has_pixel_effect_ |= effect.pixel != nullptr;
}

void PoseChain::SetContext(int station, int capture, double time_s) {
  station_ = station;
  capture_ = capture;
  time_s_ = time_s;
}

EffectContext PoseChain::Context() const {
  EffectContext context;
  context.joints = HasOffsets() ? joints_.data() : nullptr;
  context.num_joints = HasOffsets() ? robot_->NumJoints() : 0;
  context.station = station_;
  context.capture = capture_;
  context.robot = robot_;
  context.time_s = time_s_;
  return context;
}

std::vector<double> PoseChain::EffectiveOffsets(double const* const* parameters,
                                                double const* const* effect_parameters,
                                                std::vector<std::vector<double>>* d_offsets) const {
  const int m = NumOffsets();
  std::vector<double> offsets(parameters[2], parameters[2] + m);
  if (!has_kinematic_effect_) return offsets;
  const EffectContext context = Context();
  std::vector<double> delta(static_cast<size_t>(m));
  if (d_offsets != nullptr) d_offsets->assign(effects_.size(), {});
  for (size_t e = 0; e < effects_.size(); ++e) {
    if (effects_[e].kinematic == nullptr) continue;
    double* jacobian = nullptr;
    if (d_offsets != nullptr) {
      (*d_offsets)[e].assign(static_cast<size_t>(m * effects_[e].size), 0.0);
      jacobian = (*d_offsets)[e].data();
    }
    effects_[e].kinematic->Evaluate(effect_parameters[e], context, delta.data(), jacobian);
    for (int c = 0; c < m; ++c) offsets[static_cast<size_t>(c)] += delta[static_cast<size_t>(c)];
  }
  return offsets;
}

std::vector<double> PoseChain::EffectiveJoints(double const* const* effect_parameters,
                                               std::vector<std::vector<double>>* d_joints) const {
  std::vector<double> joints = joints_;
  if (!has_joint_effect_) return joints;
  const int n = robot_->NumJoints();
  const EffectContext context = Context();
  std::vector<double> delta(static_cast<size_t>(n));
  if (d_joints != nullptr) d_joints->assign(effects_.size(), {});
  for (size_t e = 0; e < effects_.size(); ++e) {
    if (effects_[e].joint == nullptr) continue;
    double* jacobian = nullptr;
    if (d_joints != nullptr) {
      (*d_joints)[e].assign(static_cast<size_t>(n * effects_[e].size), 0.0);
      jacobian = (*d_joints)[e].data();
    }
    effects_[e].joint->Evaluate(effect_parameters[e], context, delta.data(), jacobian);
    for (int i = 0; i < n; ++i) joints[static_cast<size_t>(i)] += delta[static_cast<size_t>(i)];
  }
  return joints;
}

Rigid3d PoseChain::SensorFromWorld(double const* const* parameters,
                                   double const* const* effect_parameters) const {
  const Rigid3d T_s_t = RigidFromPose(parameters[0]);
  const Rigid3d T_b_w = RigidFromPose(parameters[1]);
  const Rigid3d T_b_t =
      HasOffsets()
          ? ForwardKinematics<double>(
                *robot_,
                has_joint_effect_ ? EffectiveJoints(effect_parameters, nullptr).data()
                                  : joints_.data(),
                has_kinematic_effect_
                    ? EffectiveOffsets(parameters, effect_parameters, nullptr).data()
                    : parameters[2])
          : T_b_t_fixed_;
  return robocal::SensorFromWorld(T_s_t, T_b_t, T_b_w);
}

Rigid3<PoseJet> PoseChain::SensorFromWorldJet(double const* const* parameters,
                                              double const* const* effect_parameters,
                                              EffectDerivatives* derivatives) const {
  PoseJet hand_eye[kPoseSize], world_base[kPoseSize];
  PoseJet offsets[kParametersPerJoint * kMaxJoints];
  SeedJets(parameters[0], kPoseSize, kHandEyeSlot, hand_eye);
  SeedJets(parameters[1], kPoseSize, kWorldBaseSlot, world_base);
  Rigid3<PoseJet> T_b_t;
  if (HasOffsets()) {
    // The Jets stand at Delta' (= Delta without kinematic-parameter effects).
    if (has_kinematic_effect_) {
      SeedJets(EffectiveOffsets(parameters, effect_parameters, &derivatives->d_offsets).data(),
               NumOffsets(), kOffsetSlot, offsets);
    } else {
      SeedJets(parameters[2], NumOffsets(), kOffsetSlot, offsets);
    }
    if (has_joint_effect_) {
      const std::vector<double> joints = EffectiveJoints(effect_parameters, &derivatives->d_joints);
      T_b_t = ForwardKinematics<PoseJet>(*robot_, joints.data(), offsets);
    } else {
      T_b_t = ForwardKinematics<PoseJet>(*robot_, joints_.data(), offsets);
    }
  } else {
    T_b_t = T_b_t_fixed_.Cast<PoseJet>();
  }
  return robocal::SensorFromWorld(RigidFromPose<PoseJet>(hand_eye), T_b_t,
                                  RigidFromPose<PoseJet>(world_base));
}

}  // namespace robocal::cost_internal
