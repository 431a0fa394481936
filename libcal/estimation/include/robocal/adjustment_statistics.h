// Statistics of a Gauss-Markov adjustment (paper Section 5.3, eqs. 26-27;
// docs/adjustment.md "Statistics").
#pragma once

#include <vector>

#include <Eigen/Core>

#include "robocal/status.h"
#include "robocal/system_state.h"

namespace robocal {

struct ParameterEstimate {
  std::string name;     // e.g. "joint2.theta", "camera.c"
  double value = 0.0;   // SI
  double std = 0.0;     // SI; 0 when not estimated
  std::string unit;     // SI unit
  bool estimated = false;
  // Gruen (1978): T = x^2 / sigma_x^2 tests H0: x = 0 against F(1 - alpha; 1, r).
  // Meaningful for offsets and distortion; reported for every estimated
  // parameter. Infinite when sigma_x = 0 (noise-free data). NaN when not estimated.
  double T = 0.0;
  double p_value = 1.0;        // P(F(1, r) > T)
  bool significant = false;    // T > F(1 - alpha; 1, r), alpha = options.significance_alpha
  bool highly_significant = false;  // T > F(0.999; 1, r)
};

// The statistics of an adjustment at its solution x^, for any functional
// model whose residuals are whitened (adjustment_problem.h).
struct EstimationStatistics {
  double sigma0 = 0.0;                 // eq. (26)
  Eigen::MatrixXd covariance;          // C_xx = sigma0^2 N^-1, eq. (27)
  Eigen::MatrixXd correlation;
  double relative_min_eigenvalue = 0.0;  // lambda_min / lambda_max of the normalised N
  double F_threshold_alpha_01 = 0.0;   // F(0.99; 1, r)
  double F_threshold_alpha_001 = 0.0;  // F(0.999; 1, r)
};

// sigma0^2 = v^T P v / r (eq. 26), the degeneracy check of N (degeneracy.h;
// the error names the undetermined combinations of `names`), C_xx =
// sigma0^2 N^-1 (eq. 27), correlations and the F thresholds of Gruen's test.
StatusOr<EstimationStatistics> EstimateStatistics(const Eigen::MatrixXd& N,
                                                  double weighted_square_sum, int redundancy,
                                                  const std::vector<std::string>& names,
                                                  double degeneracy_threshold);

// Eq. (26): sigma0^2 = v^T P v / r. Returns sigma0 (0 when r <= 0).
double VarianceFactorSigma0(double weighted_square_sum, int redundancy);

// rho_ij = C_ij / sqrt(C_ii C_jj) (0 where a variance is 0).
Eigen::MatrixXd CorrelationFromCovariance(const Eigen::MatrixXd& covariance);

// One ParameterEstimate per value of FlattenState(state). `free_index[k]` is
// the row of parameter k in `covariance` (C_xx, eq. 27) or -1 when it is
// fixed. Gruen's test: T = x^2 / C_kk against F(1 - alpha; 1, r).
std::vector<ParameterEstimate> ParameterStatistics(const SystemState& state,
                                                   const std::vector<int>& free_index,
                                                   const Eigen::MatrixXd& covariance,
                                                   int redundancy, double alpha);

// A parameter the data do not determine (docs/adjustment.md "Convergence"):
// its standard deviation is huge against its value, Gruen's T = x^2 /
// sigma_x^2 below kMaxTUndetermined (sigma_x > 100 |x|: the estimate has not
// moved measurably from 0, or moved only by rounding), and it is held through
// its correlation with the others, the variance inflation
//   VIF_k = (N^-1)_kk N_kk = 1 / (1 - R_k^2)  (R_k: multiple correlation of
//                                               parameter k with the others)
// at least kMinVarianceInflationUndetermined (the usual multicollinearity
// bound). K2 and K3 of a low-distortion lens are the typical case
// (Levenberg-Marquardt hardly moves them: sigma(K3) ~ 1e13 |K3|); such a
// parameter is best fixed.
struct UndeterminedParameter {
  std::string name;
  double value = 0.0;
  double std = 0.0;
  double T = 0.0;
  double variance_inflation = 0.0;
};
constexpr double kMaxTUndetermined = 1e-4;
constexpr double kMinVarianceInflationUndetermined = 10.0;

// The undetermined parameters among `parameters` (ParameterStatistics at the
// same solution), with N = A^T P A over the estimated columns (free_index as
// there).
std::vector<UndeterminedParameter> UndeterminedParameters(
    const std::vector<ParameterEstimate>& parameters, const std::vector<int>& free_index,
    const Eigen::MatrixXd& N, const Eigen::MatrixXd& covariance, double sigma0,
    double max_T = kMaxTUndetermined,
    double min_variance_inflation = kMinVarianceInflationUndetermined);

// "camera.K3 = 1.2e+04 +- 3.4e+07 m^-6 (T = 1.2e-07, variance inflation 2.1e+06)"
// and the advice: "is not determined by the data; fix it (--fix camera.K3)".
std::string DescribeUndetermined(const UndeterminedParameter& parameter, const std::string& unit);

}  // namespace robocal
