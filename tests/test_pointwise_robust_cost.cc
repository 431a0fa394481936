// The loss per observation (pointwise_robust_cost.h): the square sum of the
// transformed rows is sum_i rho(|r_i|^2), and their Jacobian is the exact
// derivative (against central differences), for residuals small and large
// against the loss's scale.
#include "pointwise_robust_cost.h"

#include <cmath>
#include <random>

#include <ceres/autodiff_cost_function.h>
#include <ceres/loss_function.h>
#include <gtest/gtest.h>

namespace robocal {
namespace {

using internal::PointwiseRobustCost;
using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// 12 observations of 2 rows: r_i = (x0 cos(t_i + x1) - l_i, x2 t_i^2 + x0 x2 - k_i),
// the targets l_i, k_i spread so that some |r_i| are far beyond the scale.
constexpr int kObservations = 12;
struct PairResidual {
  template <typename T>
  bool operator()(const T* x, T* r) const {
    for (int i = 0; i < kObservations; ++i) {
      const double t = 0.3 * i;
      r[2 * i] = x[0] * cos(t + x[1]) - 0.5 * i * (i % 3 == 0 ? 4.0 : 0.1);
      r[2 * i + 1] = x[2] * t * t + x[0] * x[2] - 0.2 * i;
    }
    return true;
  }
};

ceres::CostFunction* MakePairs() {
  return new ceres::AutoDiffCostFunction<PairResidual, 2 * kObservations, 3>(new PairResidual);
}

TEST(PointwiseRobustCost, SquareSumIsTheSumOfTheLossesAndTheJacobianItsDerivative) {
  const double scale = 0.7;
  const ceres::CostFunction* plain = MakePairs();
  const PointwiseRobustCost robust(MakePairs(), 2, new ceres::CauchyLoss(scale));
  const ceres::CauchyLoss loss(scale);
  std::mt19937 random(3);
  std::normal_distribution<double> normal;
  const int rows = 2 * kObservations;
  for (int trial = 0; trial < 10; ++trial) {
    double x[] = {1.0 + normal(random), normal(random), 0.5 * normal(random)};
    const double* parameters[] = {x};
    Eigen::VectorXd r(rows), u(rows);
    RowMajorMatrix J(rows, 3);
    double* jacobians[] = {J.data()};
    ASSERT_TRUE(plain->Evaluate(parameters, r.data(), nullptr));
    ASSERT_TRUE(robust.Evaluate(parameters, u.data(), jacobians));
    double expected = 0.0;
    for (int i = 0; i < kObservations; ++i) {
      double rho[3];
      loss.Evaluate(r.segment(2 * i, 2).squaredNorm(), rho);
      expected += rho[0];
    }
    EXPECT_NEAR(u.squaredNorm(), expected, 1e-12 * expected) << "trial " << trial;
    // Central differences of the transformed rows.
    for (int k = 0; k < 3; ++k) {
      const double h = 1e-6 * std::max(1.0, std::abs(x[k]));
      Eigen::VectorXd plus(rows), minus(rows);
      const double saved = x[k];
      x[k] = saved + h;
      ASSERT_TRUE(robust.Evaluate(parameters, plus.data(), nullptr));
      x[k] = saved - h;
      ASSERT_TRUE(robust.Evaluate(parameters, minus.data(), nullptr));
      x[k] = saved;
      const Eigen::VectorXd numeric = (plus - minus) / (2.0 * h);
      EXPECT_LT((numeric - J.col(k)).norm(), 1e-6 * (1.0 + J.col(k).norm()))
          << "trial " << trial << ", parameter " << k;
    }
  }
  delete plain;
}

struct Line {
  template <typename T>
  bool operator()(const T* x, T* r) const {
    r[0] = x[0] - 1.0;
    r[1] = 2.0 * (x[0] - 1.0);
    return true;
  }
};

TEST(PointwiseRobustCost, AZeroResidualKeepsThePlainJacobian) {
  // At r_i = 0 the loss acts as rho'(0) = 1: rows and Jacobian unchanged.
  const ceres::AutoDiffCostFunction<Line, 2, 1> plain(new Line);
  const PointwiseRobustCost robust(new ceres::AutoDiffCostFunction<Line, 2, 1>(new Line), 2,
                                   new ceres::CauchyLoss(1.0));
  const double x[] = {1.0};
  const double* parameters[] = {x};
  double r[2], J[2], u[2], K[2];
  double* plain_jacobians[] = {J};
  double* robust_jacobians[] = {K};
  ASSERT_TRUE(plain.Evaluate(parameters, r, plain_jacobians));
  ASSERT_TRUE(robust.Evaluate(parameters, u, robust_jacobians));
  EXPECT_EQ(u[0], 0.0);
  EXPECT_EQ(u[1], 0.0);
  EXPECT_DOUBLE_EQ(K[0], J[0]);
  EXPECT_DOUBLE_EQ(K[1], J[1]);
}

}  // namespace
}  // namespace robocal
