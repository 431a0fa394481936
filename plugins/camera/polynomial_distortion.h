// The polynomial distortion model (Brown 1971), paper eq. (17), in HALCON
// units (docs/camera-models.md). Pure math on doubles, no state.
//
// Points on the image plane are in metres: p_d distorted, p_u undistorted.
// The model maps distorted -> undistorted; projection needs the inverse,
// which is found with Newton's method (paper Section 4).
//
// Domain: a distorted point p_d is accepted when
//   (a) det(d p_u / d p_d) > 0 at p_d (locally invertible, orientation kept),
//   (b) the radial part r_u(r) = r (1 + K1 r^2 + K2 r^4 + K3 r^6) is strictly
//       increasing on [0, r_d], i.e. g(q) = 1 + 3 K1 q + 5 K2 q^2 + 7 K3 q^3 > 0
//       for q = r^2 in [0, r_d^2] (checked exactly at the end point and the
//       critical points of g). This excludes the outer branches beyond the
//       first fold of the lens polynomial, where a Newton root would be a
//       physically meaningless second solution.
// Projection and unprojection both use this test, so every pixel that
// Unproject accepts is one that Project can produce.
#pragma once

#include <cmath>

#include <Eigen/Core>
#include <Eigen/LU>

namespace robocal::camera {

struct PolynomialDistortion {
  // Distortion parameters, in order: (K1, K2, K3, P1, P2)
  // [m^-2, m^-4, m^-6, m^-1, m^-1].
  static constexpr int kNumParameters = 5;
  using ParameterJacobian = Eigen::Matrix<double, 2, kNumParameters>;

  // Newton stops when the step is below this (metres on the image plane),
  // then takes one more step: convergence is quadratic, so that last step
  // brings the root to machine precision.
  static constexpr double kNewtonTolerance = 1e-12;
  static constexpr int kMaxNewtonIterations = 50;

  //   x_u = x_d (1 + K1 r_d^2 + K2 r_d^4 + K3 r_d^6) + P1 (r_d^2 + 2 x_d^2) + 2 P2 x_d y_d
  //   y_u = y_d (1 + K1 r_d^2 + K2 r_d^4 + K3 r_d^6) + 2 P1 x_d y_d + P2 (r_d^2 + 2 y_d^2)
  //                                                                    (17)
  // With f = 1 + K1 r^2 + K2 r^4 + K3 r^6 and h = K1 + 2 K2 r^2 + 3 K3 r^4:
  //   d x_u / d x_d = f + 2 h x_d^2 + 6 P1 x_d + 2 P2 y_d
  //   d x_u / d y_d = 2 h x_d y_d + 2 P1 y_d + 2 P2 x_d  (= d y_u / d x_d)
  //   d y_u / d y_d = f + 2 h y_d^2 + 2 P1 x_d + 6 P2 y_d
  //   d p_u / d (K1, K2, K3) = p_d (r^2, r^4, r^6)
  //   d x_u / d (P1, P2) = (r^2 + 2 x_d^2, 2 x_d y_d)
  //   d y_u / d (P1, P2) = (2 x_d y_d, r^2 + 2 y_d^2)
  //
  // Returns false outside the accepted domain (see top of file). Either
  // Jacobian may be null.
  static bool UndistortedFromDistorted(const double* params, const Eigen::Vector2d& p_d,
                                       Eigen::Vector2d* p_u, Eigen::Matrix2d* d_pu_d_pd,
                                       ParameterJacobian* d_pu_d_params) {
    Eigen::Matrix2d jacobian;
    Evaluate(params, p_d, p_u, &jacobian, d_pu_d_params);
    if (!(jacobian.determinant() > 0.0) || !RadiallyMonotone(params, p_d.squaredNorm())) {
      return false;
    }
    if (d_pu_d_pd != nullptr) *d_pu_d_pd = jacobian;
    return true;
  }

  // Inverse of (17) by Newton's method started at p_d = p_u:
  //   p_d <- p_d - (d p_u / d p_d)^-1 (p_u(p_d) - p_u)
  // Returns false when Newton does not converge (no root near p_u, e.g.
  // beyond the fold of a barrel lens), meets a singular or orientation-
  // reversing Jacobian, or the root lies outside the accepted domain.
  static bool DistortedFromUndistorted(const double* params, const Eigen::Vector2d& p_u,
                                       Eigen::Vector2d* p_d) {
    Eigen::Vector2d estimate = p_u;
    bool converged = false;
    for (int iteration = 0; iteration < kMaxNewtonIterations; ++iteration) {
      Eigen::Vector2d p_u_estimate;
      Eigen::Matrix2d jacobian;
      Evaluate(params, estimate, &p_u_estimate, &jacobian, nullptr);
      if (!(jacobian.determinant() > 0.0)) return false;
      const Eigen::Vector2d step = jacobian.inverse() * (p_u_estimate - p_u);
      estimate -= step;
      if (!estimate.allFinite()) return false;
      if (converged) break;  // the extra polishing step is done
      if (step.norm() < kNewtonTolerance) converged = true;
    }
    if (!converged) return false;
    if (!RadiallyMonotone(params, estimate.squaredNorm())) return false;
    *p_d = estimate;
    return true;
  }

  // Condition (b) at the top of the file: g(q) > 0 for q in [0, r_d2].
  // g(0) = 1; the minimum of the cubic g on the interval is at r_d2 or at a
  // root of g'(q) = 3 K1 + 10 K2 q + 21 K3 q^2 inside it.
  static bool RadiallyMonotone(const double* params, double r_d2) {
    const double k1 = params[0], k2 = params[1], k3 = params[2];
    const auto g = [&](double q) { return 1.0 + q * (3.0 * k1 + q * (5.0 * k2 + q * 7.0 * k3)); };
    if (!(g(r_d2) > 0.0)) return false;
    const auto check_critical = [&](double q) { return !(q > 0.0 && q < r_d2) || g(q) > 0.0; };
    const double a = 21.0 * k3, b = 10.0 * k2, c = 3.0 * k1;
    if (a == 0.0) {
      return b == 0.0 || check_critical(-c / b);
    }
    const double discriminant = b * b - 4.0 * a * c;
    if (discriminant < 0.0) return true;
    // Numerically stable roots of a q^2 + b q + c.
    const double t = -0.5 * (b + std::copysign(std::sqrt(discriminant), b));
    const double root1 = t / a;
    const double root2 = t != 0.0 ? c / t : root1;
    return check_critical(root1) && check_critical(root2);
  }

 private:
  // (17) and its Jacobians, without the domain test.
  static void Evaluate(const double* params, const Eigen::Vector2d& p_d, Eigen::Vector2d* p_u,
                       Eigen::Matrix2d* d_pu_d_pd, ParameterJacobian* d_pu_d_params) {
    const double k1 = params[0], k2 = params[1], k3 = params[2];
    const double p1 = params[3], p2 = params[4];
    const double x = p_d.x(), y = p_d.y();
    const double r2 = x * x + y * y;
    const double r4 = r2 * r2;
    const double r6 = r4 * r2;
    const double f = 1.0 + k1 * r2 + k2 * r4 + k3 * r6;
    (*p_u) << x * f + p1 * (r2 + 2.0 * x * x) + 2.0 * p2 * x * y,
        y * f + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * y * y);
    if (d_pu_d_pd != nullptr) {
      const double h = k1 + 2.0 * k2 * r2 + 3.0 * k3 * r4;
      const double off_diagonal = 2.0 * h * x * y + 2.0 * p1 * y + 2.0 * p2 * x;
      (*d_pu_d_pd) << f + 2.0 * h * x * x + 6.0 * p1 * x + 2.0 * p2 * y, off_diagonal,
          off_diagonal, f + 2.0 * h * y * y + 2.0 * p1 * x + 6.0 * p2 * y;
    }
    if (d_pu_d_params != nullptr) {
      (*d_pu_d_params) << x * r2, x * r4, x * r6, r2 + 2.0 * x * x, 2.0 * x * y,  //
          y * r2, y * r4, y * r6, 2.0 * x * y, r2 + 2.0 * y * y;
    }
  }
};

}  // namespace robocal::camera
