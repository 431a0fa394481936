#include "robocal/reprojection_cost.h"

#include <ceres/jet.h>

#include "robocal/kinematics.h"
#include "robocal/status.h"

namespace robocal {
namespace {

using PoseJet = ceres::Jet<double, kPoseJetSize>;
constexpr int kHandEyeSlot = 0;
constexpr int kWorldBaseSlot = kPoseSize;
constexpr int kOffsetSlot = 2 * kPoseSize;

// Seeds Jets with value values[k] and derivative slot first_slot + k.
void SeedJets(const double* values, int count, int first_slot, PoseJet* jets) {
  for (int k = 0; k < count; ++k) jets[k] = PoseJet(values[k], first_slot + k);
}

}  // namespace

CaptureReprojectionCost::CaptureReprojectionCost(const SensorModel* sensor,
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
  ROBOCAL_CHECK(robot_ != nullptr, "null robot");
  ROBOCAL_CHECK(robot_->NumJoints() <= kMaxJoints, robot_->NumJoints() << " joints");
  ROBOCAL_CHECK(static_cast<int>(joints_.size()) == robot_->NumJoints(),
                joints_.size() << " readings for " << robot_->NumJoints() << " joints");
  SetBlockSizes();
}

CaptureReprojectionCost::CaptureReprojectionCost(const SensorModel* sensor, const Rigid3d& T_b_t,
                                                 std::vector<Eigen::Vector3d> points_w,
                                                 std::vector<Eigen::Vector2d> observed_px,
                                                 std::vector<double> sqrt_weights)
    : sensor_(sensor),
      T_t_b_fixed_(T_b_t.Inverse()),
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
  set_num_residuals(2 * NumPoints());
}

Rigid3d CaptureReprojectionCost::SensorFromWorld(double const* const* parameters) const {
  const Rigid3d T_s_t = RigidFromPose(parameters[0]);
  const Rigid3d T_b_w = RigidFromPose(parameters[1]);
  const Rigid3d T_t_b =
      HasOffsets() ? ForwardKinematics<double>(*robot_, joints_.data(), parameters[2]).Inverse()
                   : T_t_b_fixed_;
  return T_s_t * T_t_b * T_b_w;
}

bool CaptureReprojectionCost::EvaluateResiduals(double const* const* parameters,
                                                double* residuals) const {
  // Residuals only (Ceres' step acceptance): T_s_w in doubles, no Jets.
  const Rigid3d T_s_w = SensorFromWorld(parameters);
  const double* intrinsics = parameters[IntrinsicsBlock()];
  Eigen::Vector2d pixel;
  for (int k = 0; k < NumPoints(); ++k) {
    if (!sensor_->Project(intrinsics, T_s_w * points_w_[k], &pixel, nullptr, nullptr)) {
      return false;
    }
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
  Rigid3<PoseJet> T_t_b;
  if (HasOffsets()) {
    SeedJets(parameters[2], num_offsets, kOffsetSlot, offsets);
    T_t_b = ForwardKinematics<PoseJet>(*robot_, joints_.data(), offsets).Inverse();
  } else {
    T_t_b = T_t_b_fixed_.Cast<PoseJet>();
  }
  const Rigid3<PoseJet> T_s_w =
      RigidFromPose<PoseJet>(hand_eye) * T_t_b * RigidFromPose<PoseJet>(world_base);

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

  Eigen::Matrix<double, 2, 3> d_pixel_d_point;
  Eigen::Matrix<double, 2, Eigen::Dynamic> d_pixel_d_intrinsics(2, num_intrinsics);
  Eigen::Vector2d pixel;
  for (int k = 0; k < NumPoints(); ++k) {
    const Eigen::Vector3d& p_w = points_w_[k];
    const Eigen::Vector3d p_s = R * p_w + t;
    if (!sensor_->Project(intrinsics, p_s, &pixel, want_pose_jacobian ? &d_pixel_d_point : nullptr,
                          d_intrinsics_out != nullptr ? &d_pixel_d_intrinsics : nullptr)) {
      return false;
    }
    const double w = sqrt_weights_[k];
    residuals[2 * k] = w * (pixel.x() - observed_px_[k].x());
    residuals[2 * k + 1] = w * (pixel.y() - observed_px_[k].y());

    if (want_pose_jacobian) {
      const Eigen::Matrix<double, 3, kPoseJetSize> d_point =
          d_column[0] * p_w.x() + d_column[1] * p_w.y() + d_column[2] * p_w.z() + d_t;
      const Eigen::Matrix<double, 2, kPoseJetSize> d_pixel = w * (d_pixel_d_point * d_point);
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
  }
  return true;
}

}  // namespace robocal
