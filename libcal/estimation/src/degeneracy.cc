#include "robocal/degeneracy.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

#include <Eigen/Eigenvalues>

namespace robocal {

std::string DescribeCombination(const Eigen::VectorXd& v, const std::vector<std::string>& names,
                                int max_terms) {
  ROBOCAL_CHECK(static_cast<size_t>(v.size()) == names.size(),
                v.size() << " coefficients for " << names.size() << " names");
  std::vector<int> order(static_cast<size_t>(v.size()));
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&v](int a, int b) { return std::abs(v(a)) > std::abs(v(b)); });
  const double largest = v.cwiseAbs().maxCoeff();
  // Sign convention: the largest coefficient is positive.
  const double sign = (!order.empty() && v(order[0]) < 0.0) ? -1.0 : 1.0;
  std::string text;
  for (int k = 0; k < static_cast<int>(order.size()) && k < max_terms; ++k) {
    const double coefficient = sign * v(order[k]);
    if (std::abs(coefficient) < 0.1 * largest) break;
    char number[32];
    std::snprintf(number, sizeof(number), "%.2f", std::abs(coefficient));
    if (k == 0) {
      text += (coefficient < 0.0 ? "-" : "");
    } else {
      text += (coefficient < 0.0 ? " - " : " + ");
    }
    text += std::string(number) + "*" + names[order[k]];
  }
  return text;
}

NormalMatrixAnalysis AnalyseNormalMatrix(const Eigen::MatrixXd& N,
                                         const std::vector<std::string>& names, double threshold) {
  const int n = static_cast<int>(N.rows());
  ROBOCAL_CHECK(N.cols() == n && static_cast<int>(names.size()) == n,
                "N is " << N.rows() << " x " << N.cols() << " with " << names.size() << " names");
  NormalMatrixAnalysis analysis;
  if (n == 0) return analysis;

  // A parameter that no observation depends on: its column of A is zero.
  const double largest_diagonal = N.diagonal().maxCoeff();
  Eigen::VectorXd scale(n);
  for (int i = 0; i < n; ++i) {
    if (!(N(i, i) > 1e-300 * std::max(largest_diagonal, 1e-300))) {
      analysis.undetermined.push_back(names[i] + " (no observation depends on it)");
      scale(i) = 1.0;
    } else {
      scale(i) = 1.0 / std::sqrt(N(i, i));
    }
  }
  if (!analysis.undetermined.empty()) return analysis;

  const Eigen::MatrixXd N_scaled = scale.asDiagonal() * N * scale.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(N_scaled);
  ROBOCAL_CHECK(eigen.info() == Eigen::Success, "eigen-decomposition failed");
  const Eigen::VectorXd& lambda = eigen.eigenvalues();  // ascending
  const double lambda_max = lambda(n - 1);
  analysis.relative_min_eigenvalue = lambda(0) / lambda_max;
  for (int k = 0; k < n && lambda(k) < threshold * lambda_max; ++k) {
    analysis.undetermined.push_back(DescribeCombination(eigen.eigenvectors().col(k), names));
  }
  if (!analysis.undetermined.empty()) return analysis;

  // N^-1 = D (V Lambda^-1 V^T) D.
  const Eigen::MatrixXd& V = eigen.eigenvectors();
  const Eigen::MatrixXd inverse_scaled = V * lambda.cwiseInverse().asDiagonal() * V.transpose();
  analysis.inverse = scale.asDiagonal() * inverse_scaled * scale.asDiagonal();
  return analysis;
}

Status DegeneracyError(const NormalMatrixAnalysis& analysis, double threshold) {
  std::string message = "degenerate pose set: undetermined parameter combinations: ";
  for (size_t k = 0; k < analysis.undetermined.size(); ++k) {
    if (k > 0) message += "; ";
    message += analysis.undetermined[k];
  }
  char numbers[96];
  std::snprintf(numbers, sizeof(numbers),
                " (smallest relative eigenvalue of the scaled normal matrix %.1e < %.0e)",
                analysis.relative_min_eigenvalue, threshold);
  message += numbers;
  message += "; choose more varied robot poses or fix one parameter of each combination (a "
             "combination of parameters that are fixed by default, e.g. camera.c, camera.sx and "
             "camera.sy or a joint offset with the hand-eye pose, is undetermined whatever the "
             "poses: keep one of them fixed)";
  return Status::Error(message);
}

}  // namespace robocal
