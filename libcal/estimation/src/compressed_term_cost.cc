#include "compressed_term_cost.h"

#include <cmath>
#include <numeric>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

namespace robocal {
namespace internal {
namespace {

using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

int NumParameterValues(const ceres::CostFunction& term) {
  const std::vector<int32_t>& sizes = term.parameter_block_sizes();
  return std::accumulate(sizes.begin(), sizes.end(), 0);
}

}  // namespace

bool CompressedTermCost::Pays(const ceres::CostFunction& term) {
  return term.num_residuals() > NumParameterValues(term) + 1;
}

CompressedTermCost::CompressedTermCost(ceres::CostFunction* term) : term_(term) {
  *mutable_parameter_block_sizes() = term_->parameter_block_sizes();
  set_num_residuals(NumParameterValues(*term_) + 1);
}

CompressedTermCost::~CompressedTermCost() = default;

bool CompressedTermCost::Evaluate(double const* const* parameters, double* residuals,
                                  double** jacobians) const {
  const int m = term_->num_residuals();
  const int rows = num_residuals();
  const std::vector<int32_t>& sizes = parameter_block_sizes();
  Eigen::Map<Eigen::VectorXd> u(residuals, rows);
  Eigen::VectorXd v(m);

  bool any_jacobian = false;
  for (size_t b = 0; jacobians != nullptr && b < sizes.size(); ++b) {
    any_jacobian = any_jacobian || jacobians[b] != nullptr;
  }
  if (!any_jacobian) {
    if (!term_->Evaluate(parameters, v.data(), nullptr)) return false;
    u.setZero();
    u(0) = v.norm();
    return true;
  }

  // The term's Jacobian over the requested blocks, side by side in A.
  std::vector<RowMajorMatrix> block_jacobians(sizes.size());
  std::vector<double*> term_jacobians(sizes.size(), nullptr);
  int n = 0;
  for (size_t b = 0; b < sizes.size(); ++b) {
    if (jacobians[b] == nullptr) continue;
    block_jacobians[b].resize(m, sizes[b]);
    term_jacobians[b] = block_jacobians[b].data();
    n += sizes[b];
  }
  if (!term_->Evaluate(parameters, v.data(), term_jacobians.data())) return false;
  Eigen::MatrixXd A(m, n);
  for (size_t b = 0, column = 0; b < sizes.size(); ++b) {
    if (jacobians[b] == nullptr) continue;
    A.middleCols(static_cast<Eigen::Index>(column), sizes[b]) = block_jacobians[b];
    column += static_cast<size_t>(sizes[b]);
  }

  // Jacobi-scaled normal matrix M = D A^T A D = V diag(lambda) V^T.
  Eigen::MatrixXd AtA = Eigen::MatrixXd::Zero(n, n);
  AtA.selfadjointView<Eigen::Lower>().rankUpdate(A.transpose());
  // d_k = 1 / |a_k|; a column of zeros (a parameter this term does not
  // see) stays zero in A_c: d_k = 0 and its inverse taken as 0.
  Eigen::VectorXd d(n), d_inverse(n);
  for (int k = 0; k < n; ++k) {
    const bool seen = AtA(k, k) > 0.0;
    d_inverse(k) = seen ? std::sqrt(AtA(k, k)) : 0.0;
    d(k) = seen ? 1.0 / d_inverse(k) : 0.0;
  }
  AtA = AtA.selfadjointView<Eigen::Lower>();
  const Eigen::MatrixXd M = d.asDiagonal() * AtA * d.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(M);
  if (eigen.info() != Eigen::Success) return false;
  const Eigen::VectorXd DAtv = d.asDiagonal() * (A.transpose() * v);
  const double largest = n > 0 ? eigen.eigenvalues()(n - 1) : 0.0;
  RowMajorMatrix compressed = RowMajorMatrix::Zero(rows, n);
  u.setZero();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);  // least-squares step, scaled
  for (int k = 0; k < n; ++k) {
    const double lambda = eigen.eigenvalues()(k);
    if (!(lambda > 1e-12 * largest)) continue;
    const double root = std::sqrt(lambda);
    const auto v_k = eigen.eigenvectors().col(k);
    compressed.row(k) = root * v_k.transpose() * d_inverse.asDiagonal();
    u(k) = v_k.dot(DAtv) / root;
    x += v_k * (v_k.dot(DAtv) / lambda);
  }
  u(rows - 1) = (v - A * (d.asDiagonal() * x)).norm();
  // The normal equations lose digits in the weak directions (|u|^2 off by
  // about 1e-12 relative); the cost must be exact, as Ceres compares it with
  // the cost at trial points, which is |v|^2 itself.
  const double norm = u.norm();
  if (norm > 0.0) u *= v.norm() / norm;

  for (size_t b = 0, column = 0; b < sizes.size(); ++b) {
    if (jacobians[b] == nullptr) continue;
    Eigen::Map<RowMajorMatrix>(jacobians[b], rows, sizes[b]) =
        compressed.middleCols(static_cast<Eigen::Index>(column), sizes[b]);
    column += static_cast<size_t>(sizes[b]);
  }
  return true;
}

}  // namespace internal
}  // namespace robocal
