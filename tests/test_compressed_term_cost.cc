// The compressed residual term (compressed_term_cost.h): its square sum,
// Gauss-Newton matrix and gradient are those of the term's own rows, with
// and without blocks held constant; a robust loss over the term sees the
// same; and an adjustment with per-capture (compressed) terms reaches the
// solution of the same data as one term per point (never compressed).
#include "compressed_term_cost.h"

#include <cmath>
#include <cstdio>
#include <random>

#include <ceres/autodiff_cost_function.h>
#include <ceres/loss_function.h>
#include <gtest/gtest.h>

#include "robocal/calibration.h"
#include "support/synthetic_scene.h"

namespace robocal {
namespace {

using internal::CompressedTermCost;
using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// r_k = a_k sin(x0 t_k + x1) + x2 t_k^2 + y0 exp(-y1 t_k) - l_k: 40 rows over
// blocks of 3 and 3 values, nonlinear in both; y2 is not used (a column of
// zeros, as a parameter that one capture does not see).
constexpr int kRows = 40;
struct CurveResidual {
  template <typename T>
  bool operator()(const T* x, const T* y, T* residual) const {
    for (int k = 0; k < kRows; ++k) {
      const double t = 0.05 * k;
      residual[k] = (1.0 + 0.1 * k) * sin(x[0] * t + x[1]) + x[2] * t * t +
                    y[0] * exp(-y[1] * t) - std::cos(3.0 * t);
    }
    return true;
  }
};

ceres::CostFunction* MakeCurve() {
  return new ceres::AutoDiffCostFunction<CurveResidual, kRows, 3, 3>(new CurveResidual);
}

struct Evaluated {
  Eigen::VectorXd residual;
  RowMajorMatrix jacobian;  // the requested blocks side by side
};

Evaluated Evaluate(const ceres::CostFunction& cost, const double* x, const double* y,
                   bool x_constant) {
  const int rows = cost.num_residuals();
  Evaluated e;
  e.residual.resize(rows);
  RowMajorMatrix J_x(rows, 3), J_y(rows, 3);
  const double* parameters[] = {x, y};
  double* jacobians[] = {x_constant ? nullptr : J_x.data(), J_y.data()};
  EXPECT_TRUE(cost.Evaluate(parameters, e.residual.data(), jacobians));
  e.jacobian.resize(rows, x_constant ? 3 : 6);
  if (x_constant) {
    e.jacobian = J_y;
  } else {
    e.jacobian << J_x, J_y;
  }
  return e;
}

TEST(CompressedTermCost, KeepsSquareSumNormalMatrixAndGradient) {
  std::mt19937 random(5);
  std::normal_distribution<double> normal;
  const ceres::CostFunction* rows = MakeCurve();
  ASSERT_TRUE(CompressedTermCost::Pays(*rows));
  const CompressedTermCost compressed(MakeCurve());
  EXPECT_EQ(compressed.num_residuals(), 3 + 3 + 1);
  for (int trial = 0; trial < 20; ++trial) {
    const double x[] = {1.0 + normal(random), normal(random), normal(random)};
    const double y[] = {normal(random), 1.0 + 0.3 * normal(random), 0.0};
    for (const bool x_constant : {false, true}) {
      const Evaluated full = Evaluate(*rows, x, y, x_constant);
      const Evaluated small = Evaluate(compressed, x, y, x_constant);
      ASSERT_TRUE(small.residual.allFinite() && small.jacobian.allFinite());
      const double scale = full.residual.squaredNorm();
      EXPECT_NEAR(small.residual.squaredNorm(), scale, 1e-12 * scale) << "trial " << trial;
      const Eigen::MatrixXd N = full.jacobian.transpose() * full.jacobian;
      const Eigen::MatrixXd N_small = small.jacobian.transpose() * small.jacobian;
      EXPECT_LT((N_small - N).norm(), 1e-11 * N.norm()) << "trial " << trial;
      const Eigen::VectorXd g = full.jacobian.transpose() * full.residual;
      const Eigen::VectorXd g_small = small.jacobian.transpose() * small.residual;
      EXPECT_LT((g_small - g).norm(), 1e-10 * (1.0 + g.norm())) << "trial " << trial;

      // A robust loss over the term: Ceres' corrected Gauss-Newton matrix
      // rho' J^T J + 2 rho'' (J^T r)(J^T r)^T and gradient rho' J^T r depend
      // on r^T r and J^T r only.
      const ceres::CauchyLoss loss(2.0);
      double rho[3], rho_small[3];
      loss.Evaluate(full.residual.squaredNorm(), rho);
      loss.Evaluate(small.residual.squaredNorm(), rho_small);
      EXPECT_NEAR(rho_small[0], rho[0], 1e-12 * rho[0]);
      const Eigen::MatrixXd H = rho[1] * N + 2.0 * rho[2] * g * g.transpose();
      const Eigen::MatrixXd H_small =
          rho_small[1] * N_small + 2.0 * rho_small[2] * g_small * g_small.transpose();
      EXPECT_LT((H_small - H).norm(), 1e-10 * H.norm()) << "trial " << trial;
    }
    // Without Jacobians (a trial point) only the square sum counts.
    Eigen::VectorXd v(kRows), u(compressed.num_residuals());
    const double* parameters[] = {x, y};
    ASSERT_TRUE(rows->Evaluate(parameters, v.data(), nullptr));
    ASSERT_TRUE(compressed.Evaluate(parameters, u.data(), nullptr));
    EXPECT_NEAR(u.squaredNorm(), v.squaredNorm(), 1e-12 * v.squaredNorm());
  }
  delete rows;
}

struct TwoRows {
  template <typename T>
  bool operator()(const T* x, T* r) const {
    r[0] = x[0] - 1.0;
    r[1] = x[1] * x[0];
    return true;
  }
};

TEST(CompressedTermCost, FewRowsAreNotCompressed) {
  const ceres::AutoDiffCostFunction<TwoRows, 2, 2> cost(new TwoRows);
  EXPECT_FALSE(CompressedTermCost::Pays(cost));  // 2 rows, 2 values + 1
}

// One term per capture (about 150 rows each: compressed) and one term per
// point (2 rows: not compressed) are the same least-squares problem.
TEST(CompressedTermCost, AdjustmentReachesTheSolutionOfUncompressedTerms) {
  testing::SceneOptions options;
  options.seed = 11;
  options.poses_per_station = 12;
  options.noise_px = 0.5;
  const testing::SyntheticScene scene = testing::MakeSyntheticScene(options);
  const SystemState start = testing::PerturbedStart(scene, 0.003, 0.01, 12);
  const CalibrationProblemInput per_capture = testing::InputFor(scene, start);
  CalibrationProblemInput per_point = per_capture;
  per_point.captures.clear();
  for (const CaptureObservations& capture : per_capture.captures) {
    for (const ImagePoint& point : capture.points) {
      CaptureObservations one = capture;
      one.points = {point};
      one.weights.clear();
      per_point.captures.push_back(one);
    }
  }
  ASSERT_GT(per_capture.captures.front().points.size(), 40u);
  const StatusOr<CalibrationResult> compressed = Calibrate(per_capture, CalibrationOptions());
  const StatusOr<CalibrationResult> uncompressed = Calibrate(per_point, CalibrationOptions());
  ASSERT_TRUE(compressed.ok()) << compressed.message();
  ASSERT_TRUE(uncompressed.ok()) << uncompressed.message();
  EXPECT_TRUE(compressed->converged && uncompressed->converged);
  EXPECT_NEAR(compressed->sigma0, uncompressed->sigma0, 1e-9 * uncompressed->sigma0);
  ASSERT_EQ(compressed->parameters.size(), uncompressed->parameters.size());
  double worst = 0.0;
  for (size_t k = 0; k < compressed->parameters.size(); ++k) {
    const ParameterEstimate& a = compressed->parameters[k];
    const ParameterEstimate& b = uncompressed->parameters[k];
    if (!b.estimated) continue;
    ASSERT_GT(b.std, 0.0) << b.name;
    worst = std::max(worst, std::abs(a.value - b.value) / b.std);
    EXPECT_NEAR(a.std, b.std, 1e-6 * b.std) << b.name;
  }
  std::printf("per capture %d iterations, per point %d; largest difference %.2g sigma\n",
              compressed->iterations, uncompressed->iterations, worst);
  // The same steps: the same solution to the digits the solve keeps (an
  // eigen-decomposition without the Jacobi scaling was 0.1 sigma off here).
  EXPECT_LT(worst, 1e-6);
}

}  // namespace
}  // namespace robocal
