// The point-to-plane conditions of one 3D scan, paper eq. (28), as one Ceres
// cost function with K residuals for its K measured points
// (docs/adjustment.md "Gauss-Helmert adjustment").
//
// For point k with measured m_k (frame s) assigned to face c(k), whose plane
// in w is pi = (n_w, o_w) (n_w . p_w = o_w, |n_w| = 1):
//   T_s_w = T_s_t(e_s) * T_t_b(q, Delta) * T_b_w(e_b)   (SensorFromWorld, rigid3.h)
//   n_s   = R_s_w n_w,   o_s = o_w + n_s . t_s_w        (plane in s: G = H^-T, eq. 2)
//   p_s,k = g(m_k, i)                                   (PointSensor::CorrectPoint)
//   d_k   = n_s . p_s,k - o_s                           (eq. 28: (G pi)^T p)
//   r_k   = sqrt(w_k) (d_k + c_k)
// with c_k = 0 by default. The Gauss-Helmert iteration (scan_calibration.h)
// linearises at the corrected observations l^_k = m_k + v_k instead: it
// passes l^_k as the point and c_k = B_k (m_k - l^_k) with B_k frozen
// (SetMisclosureTerms), so that A = d f / d x is taken at (x, l^).
// The Gauss-Helmert weight w_k = 1 / (B_k Q_ll,k B_k^T) (eq. 34), set by
// the caller from B_k = d d_k / d m_k = n_s^T d g / d m (ObservationJacobian).
// Parameter blocks, in this order (the same blocks as the camera path):
//   0  hand_eye   (6)   pose of T_s_t, eq. (1)
//   1  world_base (6)   pose of T_b_w for the scan's station
//   2  offsets    (5 n) Delta of eqs. (9)-(13)   -- kinematic mode only
//   2|3 intrinsics (N)  the sensor's interior parameters (block "camera"); absent
//                       when the sensor has none
//   then one block per model extension added with AddEffect(), in that order
// In hand-eye-only mode T_t_b = (T_b_t)^-1 is the given flange pose.
// Model extensions act through the pose chain's hooks (pose_chain.h, shared
// with the reprojection cost): T_s_w at q' = q + sum_e delta_e(q; p_e)
// (joint space) and Delta' = Delta + sum_e delta_e(q, t; p_e) (kinematic
// parameters). Target-space and sensor-space hooks (pixels) have no meaning
// for a plane condition and are refused.
//
// Derivatives (A of eq. 32): T_s_w with ceres::Jet over the 12 + 5 n pose and
// offset slots, once per scan; per face d n_s, d o_s; per point
//   d d_k / d theta = (d n_s / d theta) . p_s,k - d o_s / d theta,
//   d d_k / d i     = n_s^T d g / d i,
//   d d_k / d p_e   = d d_k / d q' * d q' / d p_e  (or through Delta').
#pragma once

#include <memory>
#include <vector>

#include <Eigen/Core>
#include <ceres/cost_function.h>

#include "robocal/reprojection_cost.h"  // EffectHooks
#include "robocal/rigid3.h"
#include "robocal/robot_model.h"
#include "robocal/sensor_model.h"

namespace robocal {

// A plane n_w . p_w = offset_m in w (|n_w| = 1).
struct WorldPlane {
  Eigen::Vector3d normal_w = Eigen::Vector3d::UnitZ();
  double offset_m = 0.0;
};

class ScanPlaneCost : public ceres::CostFunction {
 public:
  // Kinematic mode: T_b_t = ForwardKinematics(robot, joints, Delta).
  // `face[k]` indexes `planes`. Not owned: sensor, robot (must outlive the cost).
  ScanPlaneCost(const PointSensor* sensor, const RobotModel* robot, std::vector<double> joints,
                std::vector<WorldPlane> planes, std::vector<Eigen::Vector3d> measured_s,
                std::vector<int> face, std::vector<double> sqrt_weights);
  // Hand-eye-only mode: the flange pose T_b_t is given.
  ScanPlaneCost(const PointSensor* sensor, const Rigid3d& T_b_t, std::vector<WorldPlane> planes,
                std::vector<Eigen::Vector3d> measured_s, std::vector<int> face,
                std::vector<double> sqrt_weights);

  ~ScanPlaneCost() override;

  // c_k per point (metres), constant in x; empty = 0.
  void SetMisclosureTerms(std::vector<double> constant_terms);

  // One model extension with a joint-space or kinematic-parameter hook
  // (kinematic mode); appends its parameter block of effect.size values.
  void AddEffect(const EffectHooks& effect);
  // Passed to the effects (EffectContext).
  void SetContext(int station, int scan, double time_s = 0.0);

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

  bool HasOffsets() const { return robot_ != nullptr; }
  int NumPoints() const { return static_cast<int>(measured_s_.size()); }
  int IntrinsicsBlock() const { return HasOffsets() ? 3 : 2; }
  int FirstEffectBlock() const { return IntrinsicsBlock() + (sensor_->NumParameters() > 0 ? 1 : 0); }

  // T_s_w for given parameter blocks.
  Rigid3d SensorFromWorld(double const* const* parameters) const;
  // The plane of point k in s at T_s_w: (n_s, o_s).
  WorldPlane PlaneInSensor(const Rigid3d& T_s_w, int k) const;
  // Unweighted d_k at the given blocks (eq. 28), and B_k = d d_k / d m_k (1 x 3).
  double Distance(double const* const* parameters, int k,
                  Eigen::RowVector3d* d_distance_d_measured) const;

 private:
  void SetBlockSizes();

  const PointSensor* sensor_;
  const RobotModel* robot_ = nullptr;  // null in hand-eye-only mode
  std::unique_ptr<cost_internal::PoseChain> chain_;  // T_s_w with the effects
  std::vector<WorldPlane> planes_;
  std::vector<Eigen::Vector3d> measured_s_;
  std::vector<int> face_;
  std::vector<double> sqrt_weights_;
  std::vector<double> constant_terms_;  // c_k, or empty
};

// B = d d / d m = n_s^T d g(m, i) / d m for a point m measured in s against
// the plane (n_s, .) in s; and the Gauss-Helmert cofactor B Q_ll B^T.
Eigen::RowVector3d ObservationJacobian(const PointSensor& sensor, const double* intrinsics,
                                       const Eigen::Vector3d& measured_s,
                                       const Eigen::Vector3d& normal_s);

}  // namespace robocal
