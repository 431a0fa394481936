// Central-difference checks of analytic Jacobians, shared by the tests
// (STYLE.md "Tests": each analytic or autodiff Jacobian against central
// differences).
//
// A function of one or more parameter blocks, f(x_0, x_1, ...) in R^m, and
// its analytic Jacobians J_b = df/dx_b (m x size_b) are compared column by
// column with (f(x + h e_c) - f(x - h e_c)) / 2h. The step h of each column
// comes from a StepRule. Per column the result holds the 2-norm error over
// all rows; Within() turns it into a gtest assertion with a tolerance
//   |J_analytic - J_numeric| <= relative |J_numeric| + absolute + roundoff / h
// (roundoff / h is the cancellation floor of a central difference whose
// function values carry an absolute roundoff `roundoff`).
//
// Usage with a ceres::CostFunction:
//   const GradientCheckResult check = CheckCostFunctionJacobians(cost, blocks);
//   GradientTolerance tolerance;
//   tolerance.absolute = 1e-9;
//   EXPECT_TRUE(check.Within(tolerance));
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <ceres/cost_function.h>
#include <gtest/gtest.h>

namespace robocal::testing {

using ParameterBlocks = std::vector<std::vector<double>>;

// f(blocks) -> value; false when f cannot be evaluated there.
using BlockFunction = std::function<bool(const ParameterBlocks& blocks, Eigen::VectorXd* value)>;

// The step of column `column` of block `block` at `value`; `largest_slope` is
// max_r |J_analytic(r, column)| (0 when unknown).
using StepRule = std::function<double(int block, int column, double value, double largest_slope)>;

// The step that changes the largest output by about `target_change` (by the
// analytic slope), or `fallback` where the analytic column is zero: small
// against the curvature, large against roundoff.
StepRule SlopeStep(double target_change = 1e-3, double fallback = 1e-6);

// The same step for every column.
StepRule ConstantStep(double step);

struct GradientTolerance {
  double relative = 1e-6;  // times |J_numeric| of the column
  double absolute = 0.0;
  double roundoff = 0.0;   // absolute roundoff of f; adds roundoff / h
};

struct ColumnError {
  int block = 0;
  int column = 0;
  double step = 0.0;
  double error = 0.0;          // |J_analytic - J_numeric|, 2-norm over the rows
  double analytic_norm = 0.0;
  double numeric_norm = 0.0;
  // error / |J_numeric| (0 when both columns are 0; infinite when only J_numeric is).
  double Relative() const;
};

struct GradientCheckResult {
  bool evaluated = true;          // every evaluation of f succeeded
  std::string failure;            // why not, when !evaluated
  std::vector<ColumnError> columns;
  double max_abs_error = 0.0;     // max over columns of ColumnError::error
  double max_rel_error = 0.0;     // max over columns with a non-zero numeric column

  // Success when evaluated and every column is within `tolerance`; the
  // failure message lists the offending columns.
  ::testing::AssertionResult Within(const GradientTolerance& tolerance) const;
};

// Central differences of f at `blocks`, compared with `analytic[b]` (m x size_b).
GradientCheckResult CheckJacobians(const BlockFunction& f, const ParameterBlocks& blocks,
                                   const std::vector<Eigen::MatrixXd>& analytic,
                                   const StepRule& step = SlopeStep());

// One block: f(x) with analytic df/dx.
GradientCheckResult CheckJacobian(const std::function<bool(const Eigen::VectorXd&, Eigen::VectorXd*)>& f,
                                  const Eigen::VectorXd& x, const Eigen::MatrixXd& analytic,
                                  const StepRule& step = SlopeStep());

// The Jacobians a ceres::CostFunction returns from Evaluate() against
// central differences of its residuals.
GradientCheckResult CheckCostFunctionJacobians(const ceres::CostFunction& cost,
                                               const ParameterBlocks& blocks,
                                               const StepRule& step = SlopeStep());

// The central-difference Jacobian of f at x with steps[c] per column
// (no analytic reference); false when f fails anywhere.
bool NumericJacobian(const std::function<bool(const Eigen::VectorXd&, Eigen::VectorXd*)>& f,
                     const Eigen::VectorXd& x, const Eigen::VectorXd& steps,
                     Eigen::MatrixXd* jacobian);

}  // namespace robocal::testing
