#include "robocal/reprojection_cost.h"

#include "pose_jets.h"
#include "robocal/kinematics.h"
#include "robocal/status.h"

namespace robocal {
namespace {

using cost_internal::kHandEyeSlot;
using cost_internal::kOffsetSlot;
using cost_internal::kWorldBaseSlot;
using cost_internal::PoseJet;
using cost_internal::SeedJets;

}  // namespace

CaptureReprojectionCost::CaptureReprojectionCost(const ProjectiveSensor* sensor,
                                                 const RobotModel* robot,
                                                 std::vector<double> joints,
                                                 std::vector<Eigen::Vector3d> points_w,
                                                 std::vector<Eigen::Vector2d> observed_px,
                                                 std::vector<double> sqrt_weights)
    : sensor_(sensor),
      robot_(robot),
      joints_(std::move(joints)),
      points_w_(std::move(points_w)),
      observed_px_(std::move(observed_px)),
      sqrt_weights_(std::move(sqrt_weights)) {
  cost_internal::CheckKinematicInputs(robot_, joints_);
  SetBlockSizes();
}

CaptureReprojectionCost::CaptureReprojectionCost(const ProjectiveSensor* sensor, const Rigid3d& T_b_t,
                                                 std::vector<Eigen::Vector3d> points_w,
                                                 std::vector<Eigen::Vector2d> observed_px,
                                                 std::vector<double> sqrt_weights)
    : sensor_(sensor),
      T_b_t_fixed_(T_b_t),
      points_w_(std::move(points_w)),
      observed_px_(std::move(observed_px)),
      sqrt_weights_(std::move(sqrt_weights)) {
  SetBlockSizes();
}

void CaptureReprojectionCost::SetBlockSizes() {
  ROBOCAL_CHECK(sensor_ != nullptr, "null sensor");
  ROBOCAL_CHECK(!points_w_.empty(), "a capture cost needs at least one point");
  ROBOCAL_CHECK(points_w_.size() == observed_px_.size() &&
                    points_w_.size() == sqrt_weights_.size(),
                points_w_.size() << " points, " << observed_px_.size() << " observations, "
                                 << sqrt_weights_.size() << " weights");
  mutable_parameter_block_sizes()->clear();
  mutable_parameter_block_sizes()->push_back(kPoseSize);
  mutable_parameter_block_sizes()->push_back(kPoseSize);
  if (HasOffsets()) {
    mutable_parameter_block_sizes()->push_back(kParametersPerJoint * robot_->NumJoints());
  }
  mutable_parameter_block_sizes()->push_back(sensor_->NumParameters());
  for (const Effect& effect : effects_) mutable_parameter_block_sizes()->push_back(effect.size);
  set_num_residuals(2 * NumPoints());
}

CaptureReprojectionCost::Effect CaptureReprojectionCost::Effect::Of(const ParameterBlockKind& kind,
                                                                    int size) {
  Effect effect;
  effect.joint = kind.JointEffect();
  effect.target = kind.TargetEffect();
  effect.pixel = kind.PixelEffect();
  effect.kinematic = kind.KinematicEffect();
  effect.size = size;
  return effect;
}

void CaptureReprojectionCost::AddEffect(const Effect& effect) {
  const int hooks = (effect.joint != nullptr) + (effect.target != nullptr) +
                    (effect.pixel != nullptr) + (effect.kinematic != nullptr);
  ROBOCAL_CHECK(hooks == 1, "an effect has exactly one hook, got " << hooks);
  ROBOCAL_CHECK(effect.size > 0, "effect block of size " << effect.size);
  ROBOCAL_CHECK((effect.joint == nullptr && effect.kinematic == nullptr) || HasOffsets(),
                "joint-space and kinematic-parameter effects need joint readings (kinematic mode)");
  effects_.push_back(effect);
  has_joint_effect_ |= effect.joint != nullptr;
  has_kinematic_effect_ |= effect.kinematic != nullptr;
  has_target_effect_ |= effect.target != nullptr;
  has_pixel_effect_ |= effect.pixel != nullptr;
  SetBlockSizes();
}

void CaptureReprojectionCost::SetContext(int station, int capture, double time_s) {
  station_ = station;
  capture_ = capture;
  time_s_ = time_s;
}

EffectContext CaptureReprojectionCost::Context() const {
  EffectContext context;
  context.joints = HasOffsets() ? joints_.data() : nullptr;
  context.num_joints = HasOffsets() ? robot_->NumJoints() : 0;
  context.station = station_;
  context.capture = capture_;
  context.robot = robot_;
  context.time_s = time_s_;
  return context;
}

std::vector<double> CaptureReprojectionCost::EffectiveOffsets(
    double const* const* parameters, std::vector<std::vector<double>>* d_offsets) const {
  const int m = kParametersPerJoint * robot_->NumJoints();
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
    effects_[e].kinematic->Evaluate(parameters[FirstEffectBlock() + static_cast<int>(e)], context,
                                    delta.data(), jacobian);
    for (int c = 0; c < m; ++c) offsets[static_cast<size_t>(c)] += delta[static_cast<size_t>(c)];
  }
  return offsets;
}

std::vector<double> CaptureReprojectionCost::EffectiveJoints(
    double const* const* parameters, std::vector<std::vector<double>>* d_joints) const {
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
    effects_[e].joint->Evaluate(parameters[FirstEffectBlock() + static_cast<int>(e)], context,
                                delta.data(), jacobian);
    for (int i = 0; i < n; ++i) joints[static_cast<size_t>(i)] += delta[static_cast<size_t>(i)];
  }
  return joints;
}

Eigen::Vector3d CaptureReprojectionCost::EffectivePoint(
    double const* const* parameters, int k,
    std::vector<Eigen::Matrix<double, 3, Eigen::Dynamic>>* d_point) const {
  Eigen::Vector3d p_w = points_w_[static_cast<size_t>(k)];
  if (!has_target_effect_) return p_w;
  const EffectContext context = Context();
  Eigen::Vector3d delta;
  for (size_t e = 0; e < effects_.size(); ++e) {
    if (effects_[e].target == nullptr) continue;
    Eigen::Matrix<double, 3, Eigen::Dynamic>* jacobian = nullptr;
    if (d_point != nullptr) {
      (*d_point)[e].resize(3, effects_[e].size);
      jacobian = &(*d_point)[e];
    }
    effects_[e].target->Evaluate(parameters[FirstEffectBlock() + static_cast<int>(e)],
                                 points_w_[static_cast<size_t>(k)], context, &delta, jacobian);
    p_w += delta;
  }
  return p_w;
}

Eigen::Vector2d CaptureReprojectionCost::CorrectedPixel(
    double const* const* parameters, const Eigen::Vector2d& pixel, Eigen::Matrix2d* d_d_pixel,
    std::vector<Eigen::Matrix<double, 2, Eigen::Dynamic>>* d_p) const {
  if (d_d_pixel != nullptr) d_d_pixel->setIdentity();
  if (!has_pixel_effect_) return pixel;
  const EffectContext context = Context();
  Eigen::Vector2d corrected = pixel, delta;
  Eigen::Matrix2d d_delta_d_pixel;
  for (size_t e = 0; e < effects_.size(); ++e) {
    if (effects_[e].pixel == nullptr) continue;
    Eigen::Matrix<double, 2, Eigen::Dynamic>* jacobian = nullptr;
    if (d_p != nullptr) {
      (*d_p)[e].resize(2, effects_[e].size);
      jacobian = &(*d_p)[e];
    }
    // Every sensor-space effect is evaluated at the projected pixel pi(p_s).
    effects_[e].pixel->Evaluate(parameters[FirstEffectBlock() + static_cast<int>(e)], pixel,
                                context, &delta, jacobian,
                                d_d_pixel != nullptr ? &d_delta_d_pixel : nullptr);
    corrected += delta;
    if (d_d_pixel != nullptr) *d_d_pixel += d_delta_d_pixel;
  }
  return corrected;
}

Rigid3d CaptureReprojectionCost::SensorFromWorld(double const* const* parameters) const {
  const Rigid3d T_s_t = RigidFromPose(parameters[0]);
  const Rigid3d T_b_w = RigidFromPose(parameters[1]);
  const Rigid3d T_b_t =
      HasOffsets()
          ? ForwardKinematics<double>(
                *robot_,
                has_joint_effect_ ? EffectiveJoints(parameters, nullptr).data() : joints_.data(),
                has_kinematic_effect_ ? EffectiveOffsets(parameters, nullptr).data()
                                      : parameters[2])
          : T_b_t_fixed_;
  return robocal::SensorFromWorld(T_s_t, T_b_t, T_b_w);
}

bool CaptureReprojectionCost::EvaluateResiduals(double const* const* parameters,
                                                double* residuals) const {
  // Residuals only (Ceres' step acceptance): T_s_w in doubles, no Jets.
  const Rigid3d T_s_w = SensorFromWorld(parameters);
  const double* intrinsics = parameters[IntrinsicsBlock()];
  Eigen::Vector2d pixel;
  for (int k = 0; k < NumPoints(); ++k) {
    if (!sensor_->Project(intrinsics, T_s_w * EffectivePoint(parameters, k, nullptr), &pixel,
                          nullptr, nullptr)) {
      return false;
    }
    if (has_pixel_effect_) pixel = CorrectedPixel(parameters, pixel, nullptr, nullptr);
    const double w = sqrt_weights_[k];
    residuals[2 * k] = w * (pixel.x() - observed_px_[k].x());
    residuals[2 * k + 1] = w * (pixel.y() - observed_px_[k].y());
  }
  return true;
}

bool CaptureReprojectionCost::Evaluate(double const* const* parameters, double* residuals,
                                       double** jacobians) const {
  const int num_offsets = HasOffsets() ? kParametersPerJoint * robot_->NumJoints() : 0;
  const int num_intrinsics = sensor_->NumParameters();
  const double* intrinsics = parameters[IntrinsicsBlock()];
  if (jacobians == nullptr) return EvaluateResiduals(parameters, residuals);

  // T_s_w = T_s_t * T_t_b * T_b_w with derivatives w.r.t. (e_s, e_b, Delta).
  PoseJet hand_eye[kPoseSize], world_base[kPoseSize];
  PoseJet offsets[kParametersPerJoint * kMaxJoints];
  SeedJets(parameters[0], kPoseSize, kHandEyeSlot, hand_eye);
  SeedJets(parameters[1], kPoseSize, kWorldBaseSlot, world_base);
  Rigid3<PoseJet> T_b_t;
  std::vector<std::vector<double>> d_joints_d_effect;   // per effect: n x size
  std::vector<std::vector<double>> d_offsets_d_effect;  // per effect: 5 n x size
  if (HasOffsets()) {
    // The Jets stand at Delta' (= Delta without kinematic-parameter effects).
    if (has_kinematic_effect_) {
      SeedJets(EffectiveOffsets(parameters, &d_offsets_d_effect).data(), num_offsets, kOffsetSlot,
               offsets);
    } else {
      SeedJets(parameters[2], num_offsets, kOffsetSlot, offsets);
    }
    if (has_joint_effect_) {
      const std::vector<double> joints = EffectiveJoints(parameters, &d_joints_d_effect);
      T_b_t = ForwardKinematics<PoseJet>(*robot_, joints.data(), offsets);
    } else {
      T_b_t = ForwardKinematics<PoseJet>(*robot_, joints_.data(), offsets);
    }
  } else {
    T_b_t = T_b_t_fixed_.Cast<PoseJet>();
  }
  const Rigid3<PoseJet> T_s_w = robocal::SensorFromWorld(
      RigidFromPose<PoseJet>(hand_eye), T_b_t, RigidFromPose<PoseJet>(world_base));

  Eigen::Matrix3d R;
  Eigen::Vector3d t;
  // d_column[j] = d R(:, j) / d slots (3 x kPoseJetSize); d_t = d t / d slots.
  Eigen::Matrix<double, 3, kPoseJetSize> d_column[3], d_t;
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) {
      R(row, col) = T_s_w.rotation(row, col).a;
      d_column[col].row(row) = T_s_w.rotation(row, col).v.transpose();
    }
    t(row) = T_s_w.translation(row).a;
    d_t.row(row) = T_s_w.translation(row).v.transpose();
  }

  const bool want_pose_jacobian =
      jacobians != nullptr && (jacobians[0] != nullptr || jacobians[1] != nullptr ||
                               (HasOffsets() && jacobians[2] != nullptr));
  double* d_intrinsics_out = jacobians != nullptr ? jacobians[IntrinsicsBlock()] : nullptr;

  const bool want_effect_jacobian = [&] {
    for (size_t e = 0; e < effects_.size(); ++e) {
      if (jacobians[FirstEffectBlock() + static_cast<int>(e)] != nullptr) return true;
    }
    return false;
  }();
  // Joint-space effects act through d r / d q' = the theta (revolute) or d
  // (prismatic) offset slot of each joint.
  std::vector<int> joint_slot;
  if (has_joint_effect_) {
    for (int i = 0; i < robot_->NumJoints(); ++i) {
      const bool revolute = robot_->joints[static_cast<size_t>(i)].type == JointType::kRevolute;
      joint_slot.push_back(kOffsetSlot + kParametersPerJoint * i +
                           (revolute ? kJointTheta : kJointD));
    }
  }
  const bool need_d_point = want_pose_jacobian || want_effect_jacobian;

  Eigen::Matrix<double, 2, 3> d_pixel_d_point;
  Eigen::Matrix<double, 2, Eigen::Dynamic> d_pixel_d_intrinsics(2, num_intrinsics);
  Eigen::Matrix2d d_corrected_d_pixel = Eigen::Matrix2d::Identity();
  std::vector<Eigen::Matrix<double, 3, Eigen::Dynamic>> d_target(effects_.size());
  std::vector<Eigen::Matrix<double, 2, Eigen::Dynamic>> d_pixel_effect(effects_.size());
  Eigen::Vector2d pixel;
  for (int k = 0; k < NumPoints(); ++k) {
    const Eigen::Vector3d p_w =
        EffectivePoint(parameters, k, want_effect_jacobian ? &d_target : nullptr);
    const Eigen::Vector3d p_s = R * p_w + t;
    if (!sensor_->Project(intrinsics, p_s, &pixel, need_d_point ? &d_pixel_d_point : nullptr,
                          d_intrinsics_out != nullptr ? &d_pixel_d_intrinsics : nullptr)) {
      return false;
    }
    if (has_pixel_effect_) {
      pixel = CorrectedPixel(parameters, pixel, &d_corrected_d_pixel,
                             want_effect_jacobian ? &d_pixel_effect : nullptr);
      if (need_d_point) d_pixel_d_point = d_corrected_d_pixel * d_pixel_d_point;
      if (d_intrinsics_out != nullptr) {
        d_pixel_d_intrinsics = d_corrected_d_pixel * d_pixel_d_intrinsics;
      }
    }
    const double w = sqrt_weights_[k];
    residuals[2 * k] = w * (pixel.x() - observed_px_[k].x());
    residuals[2 * k + 1] = w * (pixel.y() - observed_px_[k].y());

    Eigen::Matrix<double, 2, kPoseJetSize> d_pixel;
    if (want_pose_jacobian ||
        ((has_joint_effect_ || has_kinematic_effect_) && want_effect_jacobian)) {
      const Eigen::Matrix<double, 3, kPoseJetSize> d_point =
          d_column[0] * p_w.x() + d_column[1] * p_w.y() + d_column[2] * p_w.z() + d_t;
      d_pixel = w * (d_pixel_d_point * d_point);
    }
    if (want_pose_jacobian) {
      const int slots[3] = {kHandEyeSlot, kWorldBaseSlot, kOffsetSlot};
      const int sizes[3] = {kPoseSize, kPoseSize, num_offsets};
      for (int block = 0; block < (HasOffsets() ? 3 : 2); ++block) {
        double* out = jacobians[block];
        if (out == nullptr) continue;
        for (int row = 0; row < 2; ++row) {
          for (int c = 0; c < sizes[block]; ++c) {
            out[(2 * k + row) * sizes[block] + c] = d_pixel(row, slots[block] + c);
          }
        }
      }
    }
    if (d_intrinsics_out != nullptr) {
      for (int row = 0; row < 2; ++row) {
        for (int c = 0; c < num_intrinsics; ++c) {
          d_intrinsics_out[(2 * k + row) * num_intrinsics + c] = w * d_pixel_d_intrinsics(row, c);
        }
      }
    }
    for (size_t e = 0; e < effects_.size() && want_effect_jacobian; ++e) {
      double* out = jacobians[FirstEffectBlock() + static_cast<int>(e)];
      if (out == nullptr) continue;
      const int size = effects_[e].size;
      Eigen::Map<Eigen::Matrix<double, 2, Eigen::Dynamic, Eigen::RowMajor>> d_effect(
          out + 2 * k * size, 2, size);
      if (effects_[e].joint != nullptr) {
        // d r / d p = sum_i d r / d q'_i * d q'_i / d p.
        const std::vector<double>& d_q = d_joints_d_effect[e];
        d_effect.setZero();
        for (size_t i = 0; i < joint_slot.size(); ++i) {
          for (int c = 0; c < size; ++c) {
            d_effect.col(c) += d_pixel.col(joint_slot[i]) * d_q[i * size + c];
          }
        }
      } else if (effects_[e].kinematic != nullptr) {
        // d r / d p = sum_c d r / d Delta'_c * d Delta'_c / d p.
        const std::vector<double>& d_offsets = d_offsets_d_effect[e];
        d_effect.setZero();
        for (int c = 0; c < num_offsets; ++c) {
          for (int col = 0; col < size; ++col) {
            const double factor = d_offsets[static_cast<size_t>(c * size + col)];
            if (factor != 0.0) d_effect.col(col) += d_pixel.col(kOffsetSlot + c) * factor;
          }
        }
      } else if (effects_[e].target != nullptr) {
        d_effect = w * (d_pixel_d_point * R * d_target[e]);
      } else {
        d_effect = w * d_pixel_effect[e];
      }
    }
  }
  return true;
}

}  // namespace robocal
