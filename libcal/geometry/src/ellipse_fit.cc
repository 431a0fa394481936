#include "robocal/ellipse_fit.h"

#include <cmath>

#include <Eigen/Dense>

namespace robocal {

Eigen::Vector2d Ellipse::PointAt(double t) const {
  const Eigen::Vector2d u(std::cos(phi), std::sin(phi));
  const Eigen::Vector2d v(-std::sin(phi), std::cos(phi));
  return centre + a * std::cos(t) * u + b * std::sin(t) * v;
}

Eigen::Vector2d Ellipse::NormalAt(double t) const {
  // Gradient of (x_u/a)^2 + (y_v/b)^2 at the point: (cos t / a) u + (sin t / b) v.
  const Eigen::Vector2d u(std::cos(phi), std::sin(phi));
  const Eigen::Vector2d v(-std::sin(phi), std::cos(phi));
  return (std::cos(t) / a * u + std::sin(t) / b * v).normalized();
}

double Ellipse::ParameterOf(const Eigen::Vector2d& p) const {
  const Eigen::Vector2d d = p - centre;
  const double xu = d.x() * std::cos(phi) + d.y() * std::sin(phi);
  const double yv = -d.x() * std::sin(phi) + d.y() * std::cos(phi);
  return std::atan2(yv / b, xu / a);
}

std::vector<Eigen::Vector2d> Ellipse::Sample(int n) const {
  std::vector<Eigen::Vector2d> points;
  points.reserve(n);
  for (int k = 0; k < n; ++k) points.push_back(PointAt(2.0 * M_PI * k / n));
  return points;
}

namespace {

// Centre, axes and angle of the conic (A, B, C, D, E, F), or nullopt if it is
// not a real ellipse.
std::optional<Ellipse> EllipseFromConic(Eigen::Matrix<double, 6, 1> q) {
  if (q(0) + q(2) < 0.0) q = -q;  // make the quadratic form positive definite
  const double A = q(0), B = q(1), C = q(2), D = q(3), E = q(4), F = q(5);
  const double det = 4.0 * A * C - B * B;
  if (!(det > 0.0)) return std::nullopt;
  Ellipse e;
  // Centre: grad Q = 0  <=>  [2A B; B 2C] c = -[D; E].
  e.centre.x() = (B * E - 2.0 * C * D) / det;
  e.centre.y() = (B * D - 2.0 * A * E) / det;
  // Q at the centre; the quadratic form M = [A B/2; B/2 C] then gives the axes.
  const double f0 = A * e.centre.x() * e.centre.x() + B * e.centre.x() * e.centre.y() +
                    C * e.centre.y() * e.centre.y() + D * e.centre.x() + E * e.centre.y() + F;
  Eigen::Matrix2d m;
  m << A, B / 2.0, B / 2.0, C;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(m);
  const Eigen::Vector2d lambda = eig.eigenvalues();  // ascending
  // x^T M x = -f0 on the boundary: semi-axis along eigenvector i is sqrt(-f0 / lambda_i).
  const double s0 = -f0 / lambda(0), s1 = -f0 / lambda(1);
  if (!(s0 > 0.0) || !(s1 > 0.0)) return std::nullopt;
  e.a = std::sqrt(s0);  // smallest eigenvalue -> major axis
  e.b = std::sqrt(s1);
  const Eigen::Vector2d major = eig.eigenvectors().col(0);
  e.phi = std::atan2(major.y(), major.x());
  return e;
}

}  // namespace

std::optional<Ellipse> FitEllipse(const std::vector<Eigen::Vector2d>& points) {
  const int n = static_cast<int>(points.size());
  if (n < 6) return std::nullopt;
  // Normalise: centroid to the origin, mean distance sqrt(2), for conditioning.
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : points) mean += p;
  mean /= n;
  double spread = 0.0;
  for (const auto& p : points) spread += (p - mean).norm();
  spread /= n;
  if (!(spread > 0.0)) return std::nullopt;
  const double scale = std::sqrt(2.0) / spread;

  // Halir-Flusser: D1 = [x^2 xy y^2], D2 = [x y 1]; S1 = D1'D1, S2 = D1'D2, S3 = D2'D2.
  Eigen::Matrix3d s1 = Eigen::Matrix3d::Zero(), s2 = Eigen::Matrix3d::Zero(),
                  s3 = Eigen::Matrix3d::Zero();
  for (const auto& p : points) {
    const double x = (p.x() - mean.x()) * scale, y = (p.y() - mean.y()) * scale;
    const Eigen::Vector3d d1(x * x, x * y, y * y), d2(x, y, 1.0);
    s1 += d1 * d1.transpose();
    s2 += d1 * d2.transpose();
    s3 += d2 * d2.transpose();
  }
  Eigen::FullPivLU<Eigen::Matrix3d> s3_lu(s3);
  if (!s3_lu.isInvertible()) return std::nullopt;
  const Eigen::Matrix3d t = -s3_lu.solve(s2.transpose());  // a2 = T a1
  const Eigen::Matrix3d m = s1 + s2 * t;                     // reduced scatter matrix
  // C1^-1 M with C1 = [0 0 2; 0 -1 0; 2 0 0] (the constraint 4AC - B^2).
  Eigen::Matrix3d c1_inv_m;
  c1_inv_m.row(0) = m.row(2) / 2.0;
  c1_inv_m.row(1) = -m.row(1);
  c1_inv_m.row(2) = m.row(0) / 2.0;
  Eigen::EigenSolver<Eigen::Matrix3d> eig(c1_inv_m);
  int best = -1;
  double best_value = 0.0;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d v = eig.eigenvectors().col(i).real();
    const double constraint = 4.0 * v(0) * v(2) - v(1) * v(1);
    if (constraint > 0.0 && (best < 0 || std::abs(eig.eigenvalues()(i).real()) < best_value)) {
      best = i;
      best_value = std::abs(eig.eigenvalues()(i).real());
    }
  }
  if (best < 0) return std::nullopt;
  const Eigen::Vector3d a1 = eig.eigenvectors().col(best).real();
  const Eigen::Vector3d a2 = t * a1;
  Eigen::Matrix<double, 6, 1> q;
  q << a1, a2;
  std::optional<Ellipse> e = EllipseFromConic(q);
  if (!e) return std::nullopt;
  // Undo the normalisation: p = mean + x / scale.
  e->centre = mean + e->centre / scale;
  e->a /= scale;
  e->b /= scale;
  return e;
}

double EllipseFitRms(const Ellipse& ellipse, const std::vector<Eigen::Vector2d>& points) {
  if (points.empty()) return 0.0;
  const double c = std::cos(ellipse.phi), s = std::sin(ellipse.phi);
  double sum = 0.0;
  for (const auto& p : points) {
    const Eigen::Vector2d d = p - ellipse.centre;
    const double xu = (d.x() * c + d.y() * s) / ellipse.a;
    const double yv = (-d.x() * s + d.y() * c) / ellipse.b;
    const double q = xu * xu + yv * yv - 1.0;
    // |grad| of q in pixels: 2 * |(xu / a, yv / b)|.
    const double g = 2.0 * std::hypot(xu / ellipse.a, yv / ellipse.b);
    const double dist = g > 0.0 ? q / g : 0.0;
    sum += dist * dist;
  }
  return std::sqrt(sum / points.size());
}

}  // namespace robocal
