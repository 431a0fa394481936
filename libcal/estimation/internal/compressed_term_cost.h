// A residual term as the Levenberg-Marquardt solve sees it: its m whitened
// rows compressed to n + 1, n the number of the term's parameter values
// (docs/adjustment.md "Performance").
//
// With v (m) and A (m x n) the term's whitened residual and Jacobian over
// the blocks Ceres asks for, D = diag(1 / |a_k|) the Jacobi scaling of its
// columns and the eigen-decomposition of the scaled normal matrix
//   D A^T A D = V diag(lambda) V^T,
// the compressed Jacobian and residual are, for each lambda_k > 1e-12 max lambda,
//   row k of A_c = sqrt(lambda_k) v_k^T D^-1,   u_k = v_k^T D A^T v / sqrt(lambda_k),
// other rows zero, and one last row carries the rest of the square sum with
// a zero Jacobian,
//   u_{n+1} = |v - A D x|,   x = sum_k v_k v_k^T D A^T v / lambda_k
// (the part of v that the term's own least-squares step leaves). Then
//   u^T u = v^T v,   A_c^T A_c = A^T A,   A_c^T u = A^T v
// (u rescaled to |v| exactly; the directions left out carry less than 1e-12
// of the scaled information): the cost, its gradient, the Gauss-Newton
// matrix, Ceres' Jacobi scaling (column norms) and a robust loss over the
// term (a function of v^T v and of A^T v) are those of the m rows, and the
// solve's steps do not change. Ceres holds (n + 1) x n values per term
// instead of m x n (a 700-point capture: 53 x 52 instead of 1400 x 52). A
// rank-deficient A (one image does not determine the kinematics) is the
// usual case. The scaling matters: the columns differ by 10^9 (camera.sx
// against camera.kappa), so unscaled eigenvalues would drop real directions.
// (Householder QR, A = Q R, u = Q^T v, gives the same to the last digit and
// needs no threshold, but takes twice the time: 2 m n^2 against m n^2.)
//
// Without Jacobians (Ceres' trial points, cost only) the residual is
// (|v|, 0, ..., 0). The statistics (AdjustmentProblem::Linearize and the
// tests) evaluate the uncompressed term.
#pragma once

#include <memory>

#include <ceres/cost_function.h>

namespace robocal {
namespace internal {

class CompressedTermCost : public ceres::CostFunction {
 public:
  // Compressing pays when the term has more rows than its parameters + 1.
  static bool Pays(const ceres::CostFunction& term);

  // Takes `term` (its rows are whitened).
  explicit CompressedTermCost(ceres::CostFunction* term);
  ~CompressedTermCost() override;

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  std::unique_ptr<ceres::CostFunction> term_;
};

}  // namespace internal
}  // namespace robocal
