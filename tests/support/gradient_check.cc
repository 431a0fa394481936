#include "gradient_check.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace robocal::testing {

StepRule SlopeStep(double target_change, double fallback) {
  return [target_change, fallback](int, int, double, double largest_slope) {
    return largest_slope > 0.0 ? target_change / largest_slope : fallback;
  };
}

StepRule ConstantStep(double step) {
  return [step](int, int, double, double) { return step; };
}

double ColumnError::Relative() const {
  if (numeric_norm > 0.0) return error / numeric_norm;
  return error > 0.0 ? std::numeric_limits<double>::infinity() : 0.0;
}

::testing::AssertionResult GradientCheckResult::Within(const GradientTolerance& tolerance) const {
  if (!evaluated) return ::testing::AssertionFailure() << "evaluation failed: " << failure;
  std::ostringstream bad;
  int count = 0;
  for (const ColumnError& c : columns) {
    const double bound =
        tolerance.relative * c.numeric_norm + tolerance.absolute + tolerance.roundoff / c.step;
    if (c.error <= bound) continue;
    if (++count <= 10) {
      bad << "\n  block " << c.block << " column " << c.column << ": |J_a - J_n| " << c.error
          << " > " << bound << " (|J_a| " << c.analytic_norm << ", |J_n| " << c.numeric_norm
          << ", h " << c.step << ")";
    }
  }
  if (count == 0) {
    return ::testing::AssertionSuccess() << columns.size() << " columns, max abs error "
                                         << max_abs_error << ", max rel error " << max_rel_error;
  }
  return ::testing::AssertionFailure() << count << " of " << columns.size()
                                       << " Jacobian columns off:" << bad.str();
}

GradientCheckResult CheckJacobians(const BlockFunction& f, const ParameterBlocks& blocks,
                                   const std::vector<Eigen::MatrixXd>& analytic,
                                   const StepRule& step) {
  GradientCheckResult result;
  if (analytic.size() != blocks.size()) {
    result.evaluated = false;
    result.failure = std::to_string(blocks.size()) + " blocks, " +
                     std::to_string(analytic.size()) + " analytic Jacobians";
    return result;
  }
  ParameterBlocks x = blocks;
  Eigen::VectorXd plus, minus;
  for (size_t b = 0; b < x.size(); ++b) {
    for (size_t c = 0; c < x[b].size(); ++c) {
      const Eigen::VectorXd column = analytic[b].col(static_cast<Eigen::Index>(c));
      const double value = x[b][c];
      const double h = step(static_cast<int>(b), static_cast<int>(c), value,
                            column.size() > 0 ? column.cwiseAbs().maxCoeff() : 0.0);
      x[b][c] = value + h;
      const bool ok_plus = f(x, &plus);
      x[b][c] = value - h;
      const bool ok_minus = f(x, &minus);
      x[b][c] = value;
      if (!ok_plus || !ok_minus || plus.size() != column.size() ||
          minus.size() != column.size()) {
        result.evaluated = false;
        result.failure = "f fails or changes size at block " + std::to_string(b) + " column " +
                         std::to_string(c) + " +- " + std::to_string(h);
        return result;
      }
      const Eigen::VectorXd numeric = (plus - minus) / (2.0 * h);
      ColumnError error;
      error.block = static_cast<int>(b);
      error.column = static_cast<int>(c);
      error.step = h;
      error.error = (column - numeric).norm();
      error.analytic_norm = column.norm();
      error.numeric_norm = numeric.norm();
      result.max_abs_error = std::max(result.max_abs_error, error.error);
      if (error.numeric_norm > 0.0) {
        result.max_rel_error = std::max(result.max_rel_error, error.Relative());
      }
      result.columns.push_back(error);
    }
  }
  return result;
}

GradientCheckResult CheckJacobian(
    const std::function<bool(const Eigen::VectorXd&, Eigen::VectorXd*)>& f,
    const Eigen::VectorXd& x, const Eigen::MatrixXd& analytic, const StepRule& step) {
  const BlockFunction wrapped = [&f](const ParameterBlocks& blocks, Eigen::VectorXd* value) {
    const Eigen::VectorXd point =
        Eigen::Map<const Eigen::VectorXd>(blocks[0].data(), static_cast<Eigen::Index>(blocks[0].size()));
    return f(point, value);
  };
  return CheckJacobians(wrapped, {std::vector<double>(x.data(), x.data() + x.size())}, {analytic},
                        step);
}

GradientCheckResult CheckCostFunctionJacobians(const ceres::CostFunction& cost,
                                               const ParameterBlocks& blocks,
                                               const StepRule& step) {
  const int rows = cost.num_residuals();
  const std::vector<int32_t>& sizes = cost.parameter_block_sizes();
  GradientCheckResult failed;
  failed.evaluated = false;
  if (sizes.size() != blocks.size()) {
    failed.failure = "cost has " + std::to_string(sizes.size()) + " blocks, given " +
                     std::to_string(blocks.size());
    return failed;
  }
  for (size_t b = 0; b < blocks.size(); ++b) {
    if (static_cast<int>(blocks[b].size()) != sizes[b]) {
      failed.failure = "block " + std::to_string(b) + " has size " +
                       std::to_string(blocks[b].size()) + ", cost expects " +
                       std::to_string(sizes[b]);
      return failed;
    }
  }
  const BlockFunction residuals = [&cost, rows](const ParameterBlocks& x, Eigen::VectorXd* value) {
    std::vector<const double*> pointers;
    for (const std::vector<double>& block : x) pointers.push_back(block.data());
    value->resize(rows);
    return cost.Evaluate(pointers.data(), value->data(), nullptr);
  };
  // Analytic Jacobians, row-major as Ceres writes them.
  std::vector<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> jacobians(
      blocks.size());
  std::vector<double*> jacobian_pointers;
  std::vector<const double*> pointers;
  for (size_t b = 0; b < blocks.size(); ++b) {
    jacobians[b].setZero(rows, sizes[b]);
    jacobian_pointers.push_back(jacobians[b].data());
    pointers.push_back(blocks[b].data());
  }
  Eigen::VectorXd value(rows);
  if (!cost.Evaluate(pointers.data(), value.data(), jacobian_pointers.data())) {
    failed.failure = "Evaluate() with Jacobians failed at the given point";
    return failed;
  }
  std::vector<Eigen::MatrixXd> analytic(jacobians.begin(), jacobians.end());
  return CheckJacobians(residuals, blocks, analytic, step);
}

bool NumericJacobian(const std::function<bool(const Eigen::VectorXd&, Eigen::VectorXd*)>& f,
                     const Eigen::VectorXd& x, const Eigen::VectorXd& steps,
                     Eigen::MatrixXd* jacobian) {
  Eigen::VectorXd point = x, plus, minus;
  for (Eigen::Index c = 0; c < x.size(); ++c) {
    point(c) = x(c) + steps(c);
    if (!f(point, &plus)) return false;
    point(c) = x(c) - steps(c);
    if (!f(point, &minus)) return false;
    point(c) = x(c);
    if (plus.size() != minus.size()) return false;
    if (c == 0) jacobian->resize(plus.size(), x.size());
    if (jacobian->rows() != plus.size()) return false;
    jacobian->col(c) = (plus - minus) / (2.0 * steps(c));
  }
  return true;
}

}  // namespace robocal::testing
