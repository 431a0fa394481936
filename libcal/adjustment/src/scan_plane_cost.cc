#include "robocal/scan_plane_cost.h"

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

Eigen::RowVector3d ObservationJacobian(const PointSensor& sensor, const double* intrinsics,
                                       const Eigen::Vector3d& measured_s,
                                       const Eigen::Vector3d& normal_s) {
  Eigen::Vector3d p_s;
  Eigen::Matrix3d d_point_d_measured;
  sensor.CorrectPoint(intrinsics, measured_s, &p_s, &d_point_d_measured, nullptr);
  return normal_s.transpose() * d_point_d_measured;
}

ScanPlaneCost::ScanPlaneCost(const PointSensor* sensor, const RobotModel* robot,
                             std::vector<double> joints, std::vector<WorldPlane> planes,
                             std::vector<Eigen::Vector3d> measured_s, std::vector<int> face,
                             std::vector<double> sqrt_weights)
    : sensor_(sensor),
      robot_(robot),
      chain_(std::make_unique<PoseChain>(robot, std::move(joints))),
      planes_(std::move(planes)),
      measured_s_(std::move(measured_s)),
      face_(std::move(face)),
      sqrt_weights_(std::move(sqrt_weights)) {
  SetBlockSizes();
}

ScanPlaneCost::ScanPlaneCost(const PointSensor* sensor, const Rigid3d& T_b_t,
                             std::vector<WorldPlane> planes, std::vector<Eigen::Vector3d> measured_s,
                             std::vector<int> face, std::vector<double> sqrt_weights)
    : sensor_(sensor),
      chain_(std::make_unique<PoseChain>(T_b_t)),
      planes_(std::move(planes)),
      measured_s_(std::move(measured_s)),
      face_(std::move(face)),
      sqrt_weights_(std::move(sqrt_weights)) {
  SetBlockSizes();
}

ScanPlaneCost::~ScanPlaneCost() = default;

void ScanPlaneCost::SetBlockSizes() {
  ROBOCAL_CHECK(sensor_ != nullptr, "null sensor");
  ROBOCAL_CHECK(!measured_s_.empty(), "a scan cost needs at least one point");
  ROBOCAL_CHECK(measured_s_.size() == face_.size() && measured_s_.size() == sqrt_weights_.size(),
                measured_s_.size() << " points, " << face_.size() << " faces, "
                                   << sqrt_weights_.size() << " weights");
  for (int f : face_) {
    ROBOCAL_CHECK(f >= 0 && f < static_cast<int>(planes_.size()),
                  "face " << f << " of " << planes_.size());
  }
  mutable_parameter_block_sizes()->clear();
  mutable_parameter_block_sizes()->push_back(kPoseSize);
  mutable_parameter_block_sizes()->push_back(kPoseSize);
  if (HasOffsets()) {
    mutable_parameter_block_sizes()->push_back(kParametersPerJoint * robot_->NumJoints());
  }
  if (sensor_->NumParameters() > 0) {
    mutable_parameter_block_sizes()->push_back(sensor_->NumParameters());
  }
  for (const EffectHooks& effect : chain_->Effects()) {
    mutable_parameter_block_sizes()->push_back(effect.size);
  }
  set_num_residuals(NumPoints());
}

void ScanPlaneCost::AddEffect(const EffectHooks& effect) {
  ROBOCAL_CHECK(effect.OnChain(), "a scan condition takes joint-space and kinematic-parameter "
                                  "effects only (the pose chain's hooks)");
  chain_->AddEffect(effect);
  SetBlockSizes();
}

void ScanPlaneCost::SetContext(int station, int scan, double time_s) {
  chain_->SetContext(station, scan, time_s);
}

void ScanPlaneCost::SetMisclosureTerms(std::vector<double> constant_terms) {
  ROBOCAL_CHECK(constant_terms.empty() || constant_terms.size() == measured_s_.size(),
                constant_terms.size() << " constant terms for " << measured_s_.size() << " points");
  constant_terms_ = std::move(constant_terms);
}

Rigid3d ScanPlaneCost::SensorFromWorld(double const* const* parameters) const {
  return chain_->SensorFromWorld(parameters, parameters + FirstEffectBlock());
}

WorldPlane ScanPlaneCost::PlaneInSensor(const Rigid3d& T_s_w, int k) const {
  const WorldPlane& plane = planes_[static_cast<size_t>(face_[static_cast<size_t>(k)])];
  WorldPlane in_s;
  in_s.normal_w = T_s_w.rotation * plane.normal_w;
  in_s.offset_m = plane.offset_m + in_s.normal_w.dot(T_s_w.translation);
  return in_s;
}

double ScanPlaneCost::Distance(double const* const* parameters, int k,
                               Eigen::RowVector3d* d_distance_d_measured) const {
  const WorldPlane plane_s = PlaneInSensor(SensorFromWorld(parameters), k);
  Eigen::Vector3d p_s;
  Eigen::Matrix3d d_point_d_measured;
  sensor_->CorrectPoint(sensor_->NumParameters() > 0 ? parameters[IntrinsicsBlock()] : nullptr,
                        measured_s_[static_cast<size_t>(k)], &p_s,
                        &d_point_d_measured, nullptr);
  if (d_distance_d_measured != nullptr) {
    *d_distance_d_measured = plane_s.normal_w.transpose() * d_point_d_measured;
  }
  return plane_s.normal_w.dot(p_s) - plane_s.offset_m;
}

bool ScanPlaneCost::Evaluate(double const* const* parameters, double* residuals,
                             double** jacobians) const {
  const int num_intrinsics = sensor_->NumParameters();
  const double* intrinsics = num_intrinsics > 0 ? parameters[IntrinsicsBlock()] : nullptr;
  if (jacobians == nullptr) {
    const Rigid3d T_s_w = SensorFromWorld(parameters);
    std::vector<WorldPlane> planes_s(planes_.size());
    for (size_t f = 0; f < planes_.size(); ++f) {
      planes_s[f].normal_w = T_s_w.rotation * planes_[f].normal_w;
      planes_s[f].offset_m = planes_[f].offset_m + planes_s[f].normal_w.dot(T_s_w.translation);
    }
    Eigen::Vector3d p_s;
    for (int k = 0; k < NumPoints(); ++k) {
      sensor_->CorrectPoint(intrinsics, measured_s_[static_cast<size_t>(k)], &p_s, nullptr, nullptr);
      const WorldPlane& plane = planes_s[static_cast<size_t>(face_[static_cast<size_t>(k)])];
      const double constant = constant_terms_.empty() ? 0.0 : constant_terms_[static_cast<size_t>(k)];
      residuals[k] =
          sqrt_weights_[static_cast<size_t>(k)] * (plane.normal_w.dot(p_s) - plane.offset_m + constant);
    }
    return true;
  }

  // T_s_w with derivatives w.r.t. (e_s, e_b, Delta), once per scan.
  const int num_offsets = chain_->NumOffsets();
  PoseChain::EffectDerivatives chain_derivatives;
  const Rigid3<PoseJet> T_s_w =
      chain_->SensorFromWorldJet(parameters, parameters + FirstEffectBlock(), &chain_derivatives);
  // Per face: n_s (value, d / d slots 3 x J) and o_s (value, d / d slots 1 x J).
  const size_t num_faces = planes_.size();
  std::vector<Eigen::Vector3d> normal_s(num_faces);
  std::vector<Eigen::Matrix<double, 3, kPoseJetSize>> d_normal_s(num_faces);
  std::vector<double> offset_s(num_faces);
  std::vector<Eigen::Matrix<double, 1, kPoseJetSize>> d_offset_s(num_faces);
  for (size_t f = 0; f < num_faces; ++f) {
    const Eigen::Matrix<PoseJet, 3, 1> n = T_s_w.rotation * planes_[f].normal_w.cast<PoseJet>();
    const PoseJet o = PoseJet(planes_[f].offset_m) + n.dot(T_s_w.translation);
    for (int r = 0; r < 3; ++r) {
      normal_s[f](r) = n(r).a;
      d_normal_s[f].row(r) = n(r).v.transpose();
    }
    offset_s[f] = o.a;
    d_offset_s[f] = o.v.transpose();
  }

  Eigen::Vector3d p_s;
  Eigen::Matrix<double, 3, Eigen::Dynamic> d_point_d_intrinsics(3, num_intrinsics);
  double* d_intrinsics_out = num_intrinsics > 0 ? jacobians[IntrinsicsBlock()] : nullptr;
  const int slots[3] = {kHandEyeSlot, kWorldBaseSlot, kOffsetSlot};
  const int sizes[3] = {kPoseSize, kPoseSize, num_offsets};
  for (int k = 0; k < NumPoints(); ++k) {
    const size_t f = static_cast<size_t>(face_[static_cast<size_t>(k)]);
    const double w = sqrt_weights_[static_cast<size_t>(k)];
    sensor_->CorrectPoint(intrinsics, measured_s_[static_cast<size_t>(k)], &p_s, nullptr,
                          d_intrinsics_out != nullptr ? &d_point_d_intrinsics : nullptr);
    const double constant = constant_terms_.empty() ? 0.0 : constant_terms_[static_cast<size_t>(k)];
    residuals[k] = w * (normal_s[f].dot(p_s) - offset_s[f] + constant);
    const Eigen::Matrix<double, 1, kPoseJetSize> d_distance =
        w * (p_s.transpose() * d_normal_s[f] - d_offset_s[f]);
    for (int block = 0; block < (HasOffsets() ? 3 : 2); ++block) {
      double* out = jacobians[block];
      if (out == nullptr) continue;
      for (int c = 0; c < sizes[block]; ++c) out[k * sizes[block] + c] = d_distance(slots[block] + c);
    }
    if (d_intrinsics_out != nullptr) {
      const Eigen::Matrix<double, 1, Eigen::Dynamic> row =
          w * normal_s[f].transpose() * d_point_d_intrinsics;
      for (int c = 0; c < num_intrinsics; ++c) d_intrinsics_out[k * num_intrinsics + c] = row(c);
    }
    const std::vector<EffectHooks>& effects = chain_->Effects();
    for (size_t e = 0; e < effects.size(); ++e) {
      double* out = jacobians[FirstEffectBlock() + static_cast<int>(e)];
      if (out == nullptr) continue;
      Eigen::Map<Eigen::Matrix<double, 1, Eigen::Dynamic, Eigen::RowMajor>> d_effect(
          out + k * effects[e].size, 1, effects[e].size);
      chain_->EffectJacobian<1>(e, chain_derivatives, d_distance, &d_effect);
    }
  }
  return true;
}

}  // namespace robocal
