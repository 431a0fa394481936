#include "pointwise_robust_cost.h"

#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "robocal/status.h"

namespace robocal {
namespace internal {
namespace {

// Below this s / (the loss's scale) the limits of g and g' at 0 hold to
// double precision (the next terms are of order s).
constexpr double kSmallSquare = 1e-12;

}  // namespace

PointwiseRobustCost::PointwiseRobustCost(ceres::CostFunction* term, int rows_per_observation,
                                         ceres::LossFunction* loss)
    : term_(term), rows_per_observation_(rows_per_observation), loss_(loss) {
  ROBOCAL_CHECK(term_ != nullptr && loss_ != nullptr, "null term or loss");
  ROBOCAL_CHECK(rows_per_observation_ > 0 && term_->num_residuals() % rows_per_observation_ == 0,
                term_->num_residuals() << " rows, " << rows_per_observation_ << " per observation");
  *mutable_parameter_block_sizes() = term_->parameter_block_sizes();
  set_num_residuals(term_->num_residuals());
}

PointwiseRobustCost::~PointwiseRobustCost() = default;

bool PointwiseRobustCost::Evaluate(double const* const* parameters, double* residuals,
                                   double** jacobians) const {
  if (!term_->Evaluate(parameters, residuals, jacobians)) return false;
  const int m = rows_per_observation_;
  const int num_observations = num_residuals() / m;
  const std::vector<int32_t>& sizes = parameter_block_sizes();
  // rho'(0) and rho''(0) set the scale of "small".
  double at_zero[3];
  loss_->Evaluate(0.0, at_zero);
  const double scale = at_zero[2] != 0.0 ? std::abs(at_zero[1] / at_zero[2]) : 1.0;
  for (int i = 0; i < num_observations; ++i) {
    Eigen::Map<Eigen::VectorXd> r(residuals + i * m, m);
    const double s = r.squaredNorm();
    double rho[3];
    loss_->Evaluate(s, rho);
    double g = 0.0, g_prime = 0.0;
    if (s < kSmallSquare * scale) {
      g = std::sqrt(at_zero[1]);
      g_prime = at_zero[2] / (4.0 * g);
    } else {
      g = std::sqrt(rho[0] / s);
      g_prime = (rho[1] * s - rho[0]) / (2.0 * s * s * g);
    }
    for (size_t b = 0; jacobians != nullptr && b < sizes.size(); ++b) {
      if (jacobians[b] == nullptr) continue;
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J(
          jacobians[b] + static_cast<Eigen::Index>(i) * m * sizes[b], m, sizes[b]);
      const Eigen::RowVectorXd rJ = r.transpose() * J;
      J = g * J + 2.0 * g_prime * r * rJ;
    }
    r *= g;
  }
  return true;
}

}  // namespace internal
}  // namespace robocal
