// A robust loss on each observation of a term instead of on the term as a
// whole (docs/adjustment.md "Gross errors", the robust start): the rows of
// observation i, r_i (m rows), are replaced by
//   r~_i = g(s_i) r_i,   s_i = r_i^T r_i,   g(s) = sqrt(rho(s) / s),
// so that r~_i^T r~_i = rho(s_i) and the term's square sum is
// sum_i rho(s_i), the objective of a loss per observation. Its Jacobian is the
// exact derivative,
//   d r~_i / dx = g(s_i) J_i + 2 g'(s_i) r_i (r_i^T J_i),
//   g'(s) = (rho'(s) s - rho(s)) / (2 s^2 g(s)),
// with the limits g(0) = sqrt(rho'(0)), g'(0) = rho''(0) / (4 sqrt(rho'(0)))
// for s -> 0. Gauss-Newton on r~ minimises the same objective as Ceres' loss
// per residual block with one block per observation, without one pose chain
// per point (a capture's chain is evaluated once for all its points).
#pragma once

#include <memory>

#include <ceres/cost_function.h>
#include <ceres/loss_function.h>

namespace robocal {
namespace internal {

class PointwiseRobustCost : public ceres::CostFunction {
 public:
  // Takes `term` (whitened rows, rows_per_observation per observation) and `loss`.
  PointwiseRobustCost(ceres::CostFunction* term, int rows_per_observation,
                      ceres::LossFunction* loss);
  ~PointwiseRobustCost() override;

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  std::unique_ptr<ceres::CostFunction> term_;
  int rows_per_observation_;
  std::unique_ptr<ceres::LossFunction> loss_;
};

}  // namespace internal
}  // namespace robocal
