#include "sigma_step_criterion.h"

#include <cmath>
#include <limits>

#include <Eigen/Cholesky>

#include "robocal/adjustment_statistics.h"

namespace robocal::internal {

double StepInSigma(const Eigen::MatrixXd& N, double sigma0, const Eigen::VectorXd& step) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const Eigen::Index n = N.rows();
  // N_s = D^-1 N D^-1, D = sqrt(diag N): (N^-1)_kk = (N_s^-1)_kk / N_kk.
  const Eigen::VectorXd d = N.diagonal().cwiseMax(0.0).cwiseSqrt();
  if (d.minCoeff() <= 0.0) return kInf;
  const Eigen::MatrixXd scaled = d.cwiseInverse().asDiagonal() * N * d.cwiseInverse().asDiagonal();
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(scaled);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) return kInf;
  const Eigen::MatrixXd inverse = ldlt.solve(Eigen::MatrixXd::Identity(n, n));
  double worst = 0.0;
  for (Eigen::Index k = 0; k < n; ++k) {
    const double sigma = sigma0 * std::sqrt(std::max(inverse(k, k), 0.0)) / d(k);
    const double size = std::abs(step(k));
    if (size == 0.0) continue;
    if (!(sigma > 0.0)) return kInf;
    worst = std::max(worst, size / sigma);
  }
  return worst;
}

SigmaStepCriterion::SigmaStepCriterion(const AdjustmentProblem& problem, double tolerance,
                                       int num_threads)
    : problem_(problem), tolerance_(tolerance), num_threads_(num_threads) {}

std::vector<double> SigmaStepCriterion::EstimatedValues() const {
  std::vector<double> values(static_cast<size_t>(problem_.NumUnknowns()), 0.0);
  for (size_t b = 0; b < problem_.Blocks().size(); ++b) {
    const ParameterBlock& block = problem_.Blocks()[b];
    const int start = problem_.BlockStart(static_cast<int>(b));
    for (int c = 0; c < block.Size(); ++c) {
      const int column = problem_.FreeIndex()[static_cast<size_t>(start + c)];
      if (column >= 0) values[static_cast<size_t>(column)] = block.values[c];
    }
  }
  return values;
}

ceres::CallbackReturnType SigmaStepCriterion::operator()(const ceres::IterationSummary& summary) {
  if (summary.iteration == 0) {
    previous_ = EstimatedValues();
    return ceres::SOLVER_CONTINUE;
  }
  if (!summary.step_is_successful) return ceres::SOLVER_CONTINUE;
  std::vector<double> current = EstimatedValues();
  Eigen::VectorXd step(static_cast<Eigen::Index>(current.size()));
  for (size_t k = 0; k < current.size(); ++k) {
    step(static_cast<Eigen::Index>(k)) = current[k] - previous_[k];
  }
  previous_ = std::move(current);
  const double cost_before = summary.cost + summary.cost_change;
  if (!(summary.cost_change <= kCheckBelowRelativeDecrease * cost_before)) {
    return ceres::SOLVER_CONTINUE;
  }
  double sigma0 = 0.0;
  if (N_.size() == 0 || !(last_step_in_sigma_ >= 0.0 && last_step_in_sigma_ < kReuseNBelow)) {
    const Linearization linearization = problem_.Linearize(num_threads_, false);
    N_ = linearization.N;
    sigma0 = VarianceFactorSigma0(linearization.weighted_square_sum, problem_.Redundancy());
  } else {
    sigma0 = VarianceFactorSigma0(problem_.WeightedSquareSum(num_threads_), problem_.Redundancy());
  }
  last_step_in_sigma_ = StepInSigma(N_, sigma0, step);
  if (last_step_in_sigma_ < tolerance_) {
    met_ = true;
    return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
  }
  return ceres::SOLVER_CONTINUE;
}

}  // namespace robocal::internal
