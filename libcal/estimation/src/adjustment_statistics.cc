#include "robocal/adjustment_statistics.h"

#include <cmath>
#include <cstdio>
#include <limits>

#include "robocal/degeneracy.h"
#include "robocal/f_distribution.h"

namespace robocal {

double VarianceFactorSigma0(double weighted_square_sum, int redundancy) {
  if (redundancy <= 0) return 0.0;
  return std::sqrt(weighted_square_sum / redundancy);
}

Eigen::MatrixXd CorrelationFromCovariance(const Eigen::MatrixXd& covariance) {
  const Eigen::Index n = covariance.rows();
  Eigen::MatrixXd correlation = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      const double denominator = std::sqrt(covariance(i, i) * covariance(j, j));
      correlation(i, j) = denominator > 0.0 ? covariance(i, j) / denominator : (i == j ? 1.0 : 0.0);
    }
  }
  return correlation;
}

std::vector<ParameterEstimate> ParameterStatistics(const SystemState& state,
                                                   const std::vector<int>& free_index,
                                                   const Eigen::MatrixXd& covariance,
                                                   int redundancy, double alpha) {
  const std::vector<NamedValue> values = FlattenState(state);
  ROBOCAL_CHECK(values.size() == free_index.size(),
                values.size() << " parameters, " << free_index.size() << " indices");
  const double d2 = static_cast<double>(std::max(redundancy, 1));
  const double threshold = FDistributionQuantile(1.0 - alpha, 1.0, d2);
  const double threshold_001 = FDistributionQuantile(0.999, 1.0, d2);
  std::vector<ParameterEstimate> estimates;
  estimates.reserve(values.size());
  for (size_t k = 0; k < values.size(); ++k) {
    ParameterEstimate estimate;
    estimate.name = values[k].name;
    estimate.value = values[k].value;
    estimate.unit = values[k].unit;
    estimate.estimated = free_index[k] >= 0;
    if (!estimate.estimated) {
      estimate.T = std::numeric_limits<double>::quiet_NaN();
      estimate.p_value = std::numeric_limits<double>::quiet_NaN();
      estimates.push_back(estimate);
      continue;
    }
    const double variance = covariance(free_index[k], free_index[k]);
    estimate.std = std::sqrt(std::max(variance, 0.0));
    const double square = estimate.value * estimate.value;
    if (variance > 0.0) {
      estimate.T = square / variance;
      estimate.p_value = FDistributionUpperTail(estimate.T, 1.0, d2);
    } else {
      // Noise-free data: sigma0 = 0, every non-zero parameter is "certain".
      estimate.T = square > 0.0 ? std::numeric_limits<double>::infinity() : 0.0;
      estimate.p_value = square > 0.0 ? 0.0 : 1.0;
    }
    estimate.significant = estimate.T > threshold;
    estimate.highly_significant = estimate.T > threshold_001;
    estimates.push_back(estimate);
  }
  return estimates;
}

std::vector<UndeterminedParameter> UndeterminedParameters(
    const std::vector<ParameterEstimate>& parameters, const std::vector<int>& free_index,
    const Eigen::MatrixXd& N, const Eigen::MatrixXd& covariance, double sigma0, double max_T,
    double min_variance_inflation) {
  ROBOCAL_CHECK(parameters.size() == free_index.size(),
                parameters.size() << " parameters, " << free_index.size() << " indices");
  std::vector<UndeterminedParameter> undetermined;
  if (!(sigma0 > 0.0)) return undetermined;  // noise-free: every sigma is 0
  for (size_t k = 0; k < parameters.size(); ++k) {
    const ParameterEstimate& p = parameters[k];
    const int column = free_index[k];
    if (!p.estimated || column < 0 || !(p.T < max_T)) continue;
    // C_kk / sigma0^2 = (N^-1)_kk.
    const double inflation = covariance(column, column) / (sigma0 * sigma0) * N(column, column);
    if (!(inflation >= min_variance_inflation)) continue;
    undetermined.push_back({p.name, p.value, p.std, p.T, inflation});
  }
  return undetermined;
}

std::string DescribeUndetermined(const UndeterminedParameter& parameter, const std::string& unit) {
  char text[320];
  std::snprintf(text, sizeof(text),
                "%s is not determined by the data: %.4g +- %.3g %s (sigma = %.3g |value|, "
                "Gruen's T = %.3g, variance inflated %.3g times by its correlation with the "
                "others); fix it (--fix %s, or \"calibration\": {\"fix\": [...]} in the dataset)",
                parameter.name.c_str(), parameter.value, parameter.std, unit.c_str(),
                parameter.value != 0.0 ? parameter.std / std::abs(parameter.value)
                                       : std::numeric_limits<double>::infinity(),
                parameter.T, parameter.variance_inflation, parameter.name.c_str());
  return text;
}

StatusOr<EstimationStatistics> EstimateStatistics(const Eigen::MatrixXd& N,
                                                  double weighted_square_sum, int redundancy,
                                                  const std::vector<std::string>& names,
                                                  double degeneracy_threshold) {
  EstimationStatistics statistics;
  statistics.sigma0 = VarianceFactorSigma0(weighted_square_sum, redundancy);
  const NormalMatrixAnalysis analysis = AnalyseNormalMatrix(N, names, degeneracy_threshold);
  if (!analysis.undetermined.empty()) return DegeneracyError(analysis, degeneracy_threshold);
  statistics.relative_min_eigenvalue = analysis.relative_min_eigenvalue;
  statistics.covariance = statistics.sigma0 * statistics.sigma0 * analysis.inverse;
  statistics.correlation = CorrelationFromCovariance(statistics.covariance);
  const double d2 = static_cast<double>(redundancy);
  statistics.F_threshold_alpha_01 = FDistributionQuantile(0.99, 1.0, d2);
  statistics.F_threshold_alpha_001 = FDistributionQuantile(0.999, 1.0, d2);
  return statistics;
}

}  // namespace robocal
