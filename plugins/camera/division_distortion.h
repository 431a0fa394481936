// The division distortion model (Lenz and Fritsch 1990), paper eq. (16), in
// HALCON units (docs/camera-models.md). Pure math on doubles, no state.
//
// Points on the image plane are in metres: p_d distorted, p_u undistorted.
// The model maps distorted -> undistorted; projection needs the inverse,
// which is analytic here.
//
// Domain: the map p_d -> p_u is invertible (a diffeomorphism onto its image)
// exactly where
//   det(d p_u / d p_d) = (1 - kappa r_d^2) / (1 + kappa r_d^2)^3 > 0,
// i.e. kappa r_d^2 < 1 (pincushion, kappa > 0) and 1 + kappa r_d^2 > 0
// (barrel, kappa < 0). The analytic inverse lands in this domain whenever
// 1 - 4 kappa r_u^2 > 0.
#pragma once

#include <cmath>

#include <Eigen/Core>

namespace robocal::camera {

struct DivisionDistortion {
  // Distortion parameters, in order: (kappa) [m^-2].
  static constexpr int kNumParameters = 1;
  using ParameterJacobian = Eigen::Matrix<double, 2, kNumParameters>;

  // p_u = p_d / (1 + kappa r_d^2),  r_d^2 = x_d^2 + y_d^2            (16)
  //
  // d p_u / d p_d   = I / s - 2 kappa p_d p_d^T / s^2,  s = 1 + kappa r_d^2
  // d p_u / d kappa = -r_d^2 p_d / s^2
  //
  // Returns false outside the invertible domain (see top of file). Either
  // Jacobian may be null.
  static bool UndistortedFromDistorted(const double* params, const Eigen::Vector2d& p_d,
                                       Eigen::Vector2d* p_u, Eigen::Matrix2d* d_pu_d_pd,
                                       ParameterJacobian* d_pu_d_params) {
    const double kappa = params[0];
    const double r_d2 = p_d.squaredNorm();
    const double s = 1.0 + kappa * r_d2;
    if (!(s > 0.0) || !(kappa * r_d2 < 1.0)) return false;
    const double inv_s = 1.0 / s;
    *p_u = inv_s * p_d;
    if (d_pu_d_pd != nullptr) {
      *d_pu_d_pd = inv_s * Eigen::Matrix2d::Identity() -
                   (2.0 * kappa * inv_s * inv_s) * (p_d * p_d.transpose());
    }
    if (d_pu_d_params != nullptr) {
      d_pu_d_params->col(0) = (-r_d2 * inv_s * inv_s) * p_d;
    }
    return true;
  }

  // Analytic inverse of (16):
  //   p_d = 2 p_u / (1 + sqrt(1 - 4 kappa r_u^2)),  r_u^2 = x_u^2 + y_u^2
  // (the root with p_d -> p_u as kappa -> 0). Returns false where
  // 1 - 4 kappa r_u^2 <= 0: no distorted point maps there (pincushion), or
  // the boundary where d p_u / d p_d is singular.
  static bool DistortedFromUndistorted(const double* params, const Eigen::Vector2d& p_u,
                                       Eigen::Vector2d* p_d) {
    const double kappa = params[0];
    const double discriminant = 1.0 - 4.0 * kappa * p_u.squaredNorm();
    if (!(discriminant > 0.0)) return false;
    *p_d = (2.0 / (1.0 + std::sqrt(discriminant))) * p_u;
    return true;
  }
};

}  // namespace robocal::camera
