// The reprojection residuals of one capture (image), paper eq. (19), as one
// Ceres cost function with 2K residuals for its K observed points
// (docs/adjustment.md "Cost function").
//
// For point k with control point p_w,k and observed pixel l_k:
//   T_s_w = T_s_t(e_s) * T_t_b(q, Delta) * T_b_w(e_b)     (once per capture,
//           SensorFromWorld in rigid3.h, the one place the chain is composed)
//   p_s,k = T_s_w * p_w,k
//   r_k   = sqrt(w_k) * (pi(p_s,k, i) - l_k)               (2 rows)
// Parameter blocks, in this order:
//   0  hand_eye   (6)  pose of T_s_t, eq. (1)
//   1  world_base (6)  pose of T_b_w for the capture's station
//   2  offsets    (5 n) Delta of eqs. (9)-(13)   -- kinematic mode only
//   2|3 intrinsics (N) interior orientation i of the sensor
//   then one block per model extension added with AddEffect(), in that order
// In hand-eye-only mode T_t_b = (T_b_t)^-1 is the given flange pose.
//
// Model extensions (parameter_blocks.h hooks) change the chain to
//   q'    = q + sum_e delta_e(q; p_e)                        joint space
//   p_w'  = p_w + sum_e delta_e(p_w; p_e)                    target space
//   l^    = pi(p_s) + sum_e delta_e(pi(p_s); p_e)            sensor space
//   Delta' = Delta + sum_e delta_e(q, t; p_e)                 kinematic parameters
// with T_s_w evaluated at q' and Delta'. Since theta_i = q_i + ... + Delta_theta_i
// (revolute; d_i for prismatic, eqs. 9-10), d r / d q_i = d r / d Delta_theta_i,
// so joint-space effects reuse the offset derivatives: d r / d p_e =
// d r / d q' * d delta_e / d p_e; kinematic-parameter effects likewise, with
// d Delta' / d Delta = I: d r / d p_e = d r / d Delta' * d delta_e / d p_e
// (d r / d Delta' is the offsets block's Jacobian, taken at Delta').
//
// Derivatives: T_s_w is evaluated once with ceres::Jet over the 12 + 5 n pose
// and offset parameters (the pose chain with its joint-space and
// kinematic-parameter hooks, pose_chain.h, shared with the scan conditions
// of scan_plane_cost.h), giving d(R, t)/d(e_s, e_b, Delta); per point
//   d p_s / d theta = dR/d theta * p_w + dt/d theta,
// chained with the sensor's analytic d pixel / d p_s and d pixel / d i.
#pragma once

#include <memory>
#include <vector>

#include <Eigen/Core>
#include <ceres/cost_function.h>

#include "robocal/parameter_blocks.h"
#include "robocal/rigid3.h"
#include "robocal/robot_model.h"
#include "robocal/sensor_model.h"

namespace robocal {

// Number of Jet derivative slots: hand_eye + world_base + offsets of the longest chain.
constexpr int kPoseJetSize = 2 * kPoseSize + kParametersPerJoint * kMaxJoints;

// One model extension at its hook (parameter_blocks.h); exactly one hook is
// set, and a parameter block of `size` values goes with it.
struct EffectHooks {
  const JointSpaceEffect* joint = nullptr;
  const TargetSpaceEffect* target = nullptr;
  const PixelSpaceEffect* pixel = nullptr;
  int size = 0;
  const KinematicParameterEffect* kinematic = nullptr;

  // The hooks of `kind` for a block of `size` values.
  static EffectHooks Of(const ParameterBlockKind& kind, int size);
  bool HasHook() const {
    return joint != nullptr || target != nullptr || pixel != nullptr || kinematic != nullptr;
  }
  // Acts on the robot's chain (joint readings or kinematic parameters).
  bool OnChain() const { return joint != nullptr || kinematic != nullptr; }
};

namespace cost_internal {
class PoseChain;
}  // namespace cost_internal

class CaptureReprojectionCost : public ceres::CostFunction {
 public:
  // Kinematic mode: T_b_t = ForwardKinematics(robot, joints, Delta).
  // `sensor` and `robot` are not owned and must outlive the cost function.
  CaptureReprojectionCost(const ProjectiveSensor* sensor, const RobotModel* robot,
                          std::vector<double> joints, std::vector<Eigen::Vector3d> points_w,
                          std::vector<Eigen::Vector2d> observed_px,
                          std::vector<double> sqrt_weights);
  // Hand-eye-only mode: the flange pose T_b_t is given.
  CaptureReprojectionCost(const ProjectiveSensor* sensor, const Rigid3d& T_b_t,
                          std::vector<Eigen::Vector3d> points_w,
                          std::vector<Eigen::Vector2d> observed_px,
                          std::vector<double> sqrt_weights);

  ~CaptureReprojectionCost() override;

  // One model extension; exactly one hook is set. Appends a parameter block
  // of `size` values. Joint-space and kinematic-parameter effects need
  // kinematic mode.
  using Effect = EffectHooks;
  void AddEffect(const Effect& effect);
  // Passed to the effects (EffectContext).
  void SetContext(int station, int capture, double time_s = 0.0);

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

  bool HasOffsets() const { return robot_ != nullptr; }
  int NumPoints() const { return static_cast<int>(points_w_.size()); }
  int IntrinsicsBlock() const { return HasOffsets() ? 3 : 2; }
  int FirstEffectBlock() const { return IntrinsicsBlock() + 1; }

  // T_s_w for given parameter blocks (for initialisation checks and tests).
  Rigid3d SensorFromWorld(double const* const* parameters) const;

 private:
  void SetBlockSizes();
  // Evaluate() without Jacobians: T_s_w in doubles.
  bool EvaluateResiduals(double const* const* parameters, double* residuals) const;
  // p_w + target-space deltas, and their d / d p_e when `d_point` is given.
  Eigen::Vector3d EffectivePoint(double const* const* parameters, int k,
                                 std::vector<Eigen::Matrix<double, 3, Eigen::Dynamic>>* d_point) const;
  // pixel + sensor-space deltas; with Jacobians: d/d pixel (2 x 2) and d/d p_e.
  Eigen::Vector2d CorrectedPixel(double const* const* parameters, const Eigen::Vector2d& pixel,
                                 Eigen::Matrix2d* d_d_pixel,
                                 std::vector<Eigen::Matrix<double, 2, Eigen::Dynamic>>* d_p) const;

  const ProjectiveSensor* sensor_;
  const RobotModel* robot_ = nullptr;  // null in hand-eye-only mode
  std::unique_ptr<cost_internal::PoseChain> chain_;  // T_s_w with the effects
  std::vector<Eigen::Vector3d> points_w_;
  std::vector<Eigen::Vector2d> observed_px_;
  std::vector<double> sqrt_weights_;
};

}  // namespace robocal
