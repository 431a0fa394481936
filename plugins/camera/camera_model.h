// The HALCON-style perspective camera (paper Section 4, eqs. 15-18;
// docs/camera-models.md), generic in the distortion model:
//
//   p_s = (x_s, y_s, z_s)                           point in the sensor frame s [m]
//   p_u = c (x_s, y_s) / z_s                        undistorted image plane point [m]  (15)
//   p_u = U(p_d; k)                                 distortion, distorted -> undistorted (16)/(17)
//   p_i = (x_d / sx + cx, y_d / sy + cy)            pixel [px]                          (18)
//
// Interior orientation vector (the plugin's parameter order):
//   [c, k_1 .. k_n, sx, sy, cx, cy],  n = Distortion::kNumParameters
// i.e. (c, kappa, sx, sy, cx, cy) for the division model and
// (c, K1, K2, K3, P1, P2, sx, sy, cx, cy) for the polynomial model.
//
// A Distortion type provides kNumParameters, UndistortedFromDistorted (U with
// its Jacobians, false outside its domain) and DistortedFromUndistorted (the
// inverse of U, false where it does not exist): see division_distortion.h.
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>

namespace robocal::camera {

// Indices into the interior orientation vector of a camera with `Distortion`.
template <typename Distortion>
struct IntrinsicsLayout {
  static constexpr int kC = 0;
  static constexpr int kFirstDistortion = 1;
  static constexpr int kSx = 1 + Distortion::kNumParameters;
  static constexpr int kSy = kSx + 1;
  static constexpr int kCx = kSx + 2;
  static constexpr int kCy = kSx + 3;
  static constexpr int kNumParameters = kSx + 4;
};

// p_i = pi(p_s, i), eqs. (15)-(18). Returns false when the point is not in
// front of the camera (z_s <= 0), the interior orientation is not physical
// (c, sx or sy <= 0), or the distortion cannot be inverted at p_u. The
// projection does not test whether p_i lies inside the image.
//
// Jacobians (either may be null), exact by the implicit function theorem on
// p_u = U(p_d; k), which holds for the analytic and the Newton inverse alike:
//   d p_d = (dU/d p_d)^-1 (d p_u - dU/dk d k)
//   d p_i / d p_s = S (dU/d p_d)^-1 (c / z_s) [1 0 -x_s/z_s; 0 1 -y_s/z_s],  S = diag(1/sx, 1/sy)
//   d p_i / d c   = S (dU/d p_d)^-1 (x_s, y_s) / z_s
//   d p_i / d k   = -S (dU/d p_d)^-1 dU/dk
//   d p_i / d sx  = (-x_d / sx^2, 0),  d p_i / d sy = (0, -y_d / sy^2)
//   d p_i / d cx  = (1, 0),            d p_i / d cy = (0, 1)
// d_pi_d_intrinsics is resized to 2 x IntrinsicsLayout<Distortion>::kNumParameters.
template <typename Distortion>
bool ProjectToPixel(const double* intrinsics, const Eigen::Vector3d& p_s, Eigen::Vector2d* p_i,
                    Eigen::Matrix<double, 2, 3>* d_pi_d_ps,
                    Eigen::Matrix<double, 2, Eigen::Dynamic>* d_pi_d_intrinsics) {
  using Layout = IntrinsicsLayout<Distortion>;
  const double c = intrinsics[Layout::kC];
  const double* k = intrinsics + Layout::kFirstDistortion;
  const double sx = intrinsics[Layout::kSx], sy = intrinsics[Layout::kSy];
  const double cx = intrinsics[Layout::kCx], cy = intrinsics[Layout::kCy];
  if (!(p_s.z() > 0.0) || !(c > 0.0) || !(sx > 0.0) || !(sy > 0.0)) return false;

  const double inv_z = 1.0 / p_s.z();
  const Eigen::Vector2d p_normalized(p_s.x() * inv_z, p_s.y() * inv_z);
  const Eigen::Vector2d p_u = c * p_normalized;  // (15)

  Eigen::Vector2d p_d;
  if (!Distortion::DistortedFromUndistorted(k, p_u, &p_d)) return false;
  // U at the root: the domain test (same as Unproject's) and dU/d p_d, dU/dk.
  Eigen::Vector2d p_u_at_root;
  Eigen::Matrix2d d_pu_d_pd;
  typename Distortion::ParameterJacobian d_pu_d_k;
  const bool want_jacobians = d_pi_d_ps != nullptr || d_pi_d_intrinsics != nullptr;
  if (!Distortion::UndistortedFromDistorted(k, p_d, &p_u_at_root, &d_pu_d_pd,
                                            want_jacobians ? &d_pu_d_k : nullptr)) {
    return false;
  }

  *p_i << p_d.x() / sx + cx, p_d.y() / sy + cy;  // (18)
  if (!want_jacobians) return true;

  // d p_i / d p_u = S (dU/d p_d)^-1
  const Eigen::Matrix2d d_pi_d_pu =
      Eigen::Vector2d(1.0 / sx, 1.0 / sy).asDiagonal() * d_pu_d_pd.inverse();
  if (d_pi_d_ps != nullptr) {
    Eigen::Matrix<double, 2, 3> d_pu_d_ps;
    d_pu_d_ps << 1.0, 0.0, -p_normalized.x(), 0.0, 1.0, -p_normalized.y();
    d_pu_d_ps *= c * inv_z;
    *d_pi_d_ps = d_pi_d_pu * d_pu_d_ps;
  }
  if (d_pi_d_intrinsics != nullptr) {
    Eigen::Matrix<double, 2, Eigen::Dynamic>& jacobian = *d_pi_d_intrinsics;
    jacobian.setZero(2, Layout::kNumParameters);
    jacobian.col(Layout::kC) = d_pi_d_pu * p_normalized;
    jacobian.template middleCols<Distortion::kNumParameters>(Layout::kFirstDistortion) =
        -d_pi_d_pu * d_pu_d_k;
    jacobian(0, Layout::kSx) = -p_d.x() / (sx * sx);
    jacobian(1, Layout::kSy) = -p_d.y() / (sy * sy);
    jacobian(0, Layout::kCx) = 1.0;
    jacobian(1, Layout::kCy) = 1.0;
  }
  return true;
}

// The ray through pixel p_i, with z = 1 (p_s = z_s * ray_s): eq. (18)
// inverted, then U applied directly, then (15) inverted:
//   p_d = ((x_i - cx) sx, (y_i - cy) sy),  p_u = U(p_d; k),  ray_s = (p_u / c, 1).
// Returns false outside the distortion's domain or for a non-physical
// interior orientation.
template <typename Distortion>
bool RayFromPixel(const double* intrinsics, const Eigen::Vector2d& p_i, Eigen::Vector3d* ray_s) {
  using Layout = IntrinsicsLayout<Distortion>;
  const double c = intrinsics[Layout::kC];
  const double sx = intrinsics[Layout::kSx], sy = intrinsics[Layout::kSy];
  if (!(c > 0.0) || !(sx > 0.0) || !(sy > 0.0)) return false;
  const Eigen::Vector2d p_d((p_i.x() - intrinsics[Layout::kCx]) * sx,
                            (p_i.y() - intrinsics[Layout::kCy]) * sy);
  Eigen::Vector2d p_u;
  if (!Distortion::UndistortedFromDistorted(intrinsics + Layout::kFirstDistortion, p_d, &p_u,
                                            nullptr, nullptr)) {
    return false;
  }
  *ray_s << p_u.x() / c, p_u.y() / c, 1.0;
  return true;
}

}  // namespace robocal::camera
