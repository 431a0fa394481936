#include "robocal/reprojection_cost.h"

#include <algorithm>

#include "pose_chain.h"
#include "pose_jets.h"
#include "robocal/status.h"

namespace robocal {
namespace {

using cost_internal::kHandEyeSlot;
using cost_internal::kOffsetSlot;
using cost_internal::kWorldBaseSlot;
using cost_internal::PoseChain;
using cost_internal::PoseJet;

}  // namespace

CaptureReprojectionCost::CaptureReprojectionCost(const ProjectiveSensor* sensor,
                                                 const RobotModel* robot,
                                                 std::vector<double> joints,
                                                 std::vector<Eigen::Vector3d> points_w,
                                                 std::vector<Eigen::Vector2d> observed_px,
                                                 std::vector<double> sqrt_weights)
    : sensor_(sensor),
      robot_(robot),
      chain_(std::make_unique<PoseChain>(robot, std::move(joints))),
      points_w_(std::move(points_w)),
      observed_px_(std::move(observed_px)),
      sqrt_weights_(std::move(sqrt_weights)) {
  SetBlockSizes();
}

CaptureReprojectionCost::CaptureReprojectionCost(const ProjectiveSensor* sensor, const Rigid3d& T_b_t,
                                                 std::vector<Eigen::Vector3d> points_w,
                                                 std::vector<Eigen::Vector2d> observed_px,
                                                 std::vector<double> sqrt_weights)
    : sensor_(sensor),
      chain_(std::make_unique<PoseChain>(T_b_t)),
      points_w_(std::move(points_w)),
      observed_px_(std::move(observed_px)),
      sqrt_weights_(std::move(sqrt_weights)) {
  SetBlockSizes();
}

CaptureReprojectionCost::~CaptureReprojectionCost() = default;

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
  for (const Effect& effect : chain_->Effects()) {
    mutable_parameter_block_sizes()->push_back(effect.size);
  }
  set_num_residuals(2 * NumPoints());
}

EffectHooks EffectHooks::Of(const ParameterBlockKind& kind, int size) {
  EffectHooks effect;
  effect.joint = kind.JointEffect();
  effect.target = kind.TargetEffect();
  effect.pixel = kind.PixelEffect();
  effect.kinematic = kind.KinematicEffect();
  effect.size = size;
  return effect;
}

void CaptureReprojectionCost::AddEffect(const Effect& effect) {
  chain_->AddEffect(effect);
  SetBlockSizes();
}

void CaptureReprojectionCost::SetContext(int station, int capture, double time_s) {
  chain_->SetContext(station, capture, time_s);
}

Eigen::Vector3d CaptureReprojectionCost::EffectivePoint(
    double const* const* parameters, int k,
    std::vector<Eigen::Matrix<double, 3, Eigen::Dynamic>>* d_point) const {
  Eigen::Vector3d p_w = points_w_[static_cast<size_t>(k)];
  if (!chain_->HasTargetEffect()) return p_w;
  const EffectContext context = chain_->Context();
  const std::vector<Effect>& effects = chain_->Effects();
  Eigen::Vector3d delta;
  for (size_t e = 0; e < effects.size(); ++e) {
    if (effects[e].target == nullptr) continue;
    Eigen::Matrix<double, 3, Eigen::Dynamic>* jacobian = nullptr;
    if (d_point != nullptr) {
      (*d_point)[e].resize(3, effects[e].size);
      jacobian = &(*d_point)[e];
    }
    effects[e].target->Evaluate(parameters[FirstEffectBlock() + static_cast<int>(e)],
                                 points_w_[static_cast<size_t>(k)], context, &delta, jacobian);
    p_w += delta;
  }
  return p_w;
}

Eigen::Vector2d CaptureReprojectionCost::CorrectedPixel(
    double const* const* parameters, const Eigen::Vector2d& pixel, Eigen::Matrix2d* d_d_pixel,
    std::vector<Eigen::Matrix<double, 2, Eigen::Dynamic>>* d_p) const {
  if (d_d_pixel != nullptr) d_d_pixel->setIdentity();
  if (!chain_->HasPixelEffect()) return pixel;
  const EffectContext context = chain_->Context();
  const std::vector<Effect>& effects = chain_->Effects();
  Eigen::Vector2d corrected = pixel, delta;
  Eigen::Matrix2d d_delta_d_pixel;
  for (size_t e = 0; e < effects.size(); ++e) {
    if (effects[e].pixel == nullptr) continue;
    Eigen::Matrix<double, 2, Eigen::Dynamic>* jacobian = nullptr;
    if (d_p != nullptr) {
      (*d_p)[e].resize(2, effects[e].size);
      jacobian = &(*d_p)[e];
    }
    // Every sensor-space effect is evaluated at the projected pixel pi(p_s).
    effects[e].pixel->Evaluate(parameters[FirstEffectBlock() + static_cast<int>(e)], pixel,
                                context, &delta, jacobian,
                                d_d_pixel != nullptr ? &d_delta_d_pixel : nullptr);
    corrected += delta;
    if (d_d_pixel != nullptr) *d_d_pixel += d_delta_d_pixel;
  }
  return corrected;
}

Rigid3d CaptureReprojectionCost::SensorFromWorld(double const* const* parameters) const {
  return chain_->SensorFromWorld(parameters, parameters + FirstEffectBlock());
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
    if (chain_->HasPixelEffect()) pixel = CorrectedPixel(parameters, pixel, nullptr, nullptr);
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
  const std::vector<Effect>& effects = chain_->Effects();
  PoseChain::EffectDerivatives chain_derivatives;
  const Rigid3<PoseJet> T_s_w =
      chain_->SensorFromWorldJet(parameters, parameters + FirstEffectBlock(), &chain_derivatives);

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
    for (size_t e = 0; e < effects.size(); ++e) {
      if (jacobians[FirstEffectBlock() + static_cast<int>(e)] != nullptr) return true;
    }
    return false;
  }();
  const bool has_chain_effect =
      std::any_of(effects.begin(), effects.end(), [](const Effect& e) { return e.OnChain(); });
  const bool need_d_point = want_pose_jacobian || want_effect_jacobian;

  Eigen::Matrix<double, 2, 3> d_pixel_d_point;
  Eigen::Matrix<double, 2, Eigen::Dynamic> d_pixel_d_intrinsics(2, num_intrinsics);
  Eigen::Matrix2d d_corrected_d_pixel = Eigen::Matrix2d::Identity();
  std::vector<Eigen::Matrix<double, 3, Eigen::Dynamic>> d_target(effects.size());
  std::vector<Eigen::Matrix<double, 2, Eigen::Dynamic>> d_pixel_effect(effects.size());
  Eigen::Vector2d pixel;
  for (int k = 0; k < NumPoints(); ++k) {
    const Eigen::Vector3d p_w =
        EffectivePoint(parameters, k, want_effect_jacobian ? &d_target : nullptr);
    const Eigen::Vector3d p_s = R * p_w + t;
    if (!sensor_->Project(intrinsics, p_s, &pixel, need_d_point ? &d_pixel_d_point : nullptr,
                          d_intrinsics_out != nullptr ? &d_pixel_d_intrinsics : nullptr)) {
      return false;
    }
    if (chain_->HasPixelEffect()) {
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
    if (want_pose_jacobian || (has_chain_effect && want_effect_jacobian)) {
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
    for (size_t e = 0; e < effects.size() && want_effect_jacobian; ++e) {
      double* out = jacobians[FirstEffectBlock() + static_cast<int>(e)];
      if (out == nullptr) continue;
      const int size = effects[e].size;
      Eigen::Map<Eigen::Matrix<double, 2, Eigen::Dynamic, Eigen::RowMajor>> d_effect(
          out + 2 * k * size, 2, size);
      if (effects[e].OnChain()) {
        chain_->EffectJacobian<2>(e, chain_derivatives, d_pixel, &d_effect);
      } else if (effects[e].target != nullptr) {
        d_effect = w * (d_pixel_d_point * R * d_target[e]);
      } else {
        d_effect = w * d_pixel_effect[e];
      }
    }
  }
  return true;
}

}  // namespace robocal
