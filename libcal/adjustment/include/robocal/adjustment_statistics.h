// Statistics of a Gauss-Markov adjustment (paper Section 5.3, eqs. 26-27;
// docs/adjustment.md "Statistics").
#pragma once

#include <vector>

#include <Eigen/Core>

#include "robocal/calibration.h"
#include "robocal/system_state.h"

namespace robocal {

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

}  // namespace robocal
