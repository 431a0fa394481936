// Geometric degeneracy of a pose set (paper Section 5.5; docs/adjustment.md
// "Degeneracy"): a near-singular normal matrix N = A^T P A is reported by
// naming the parameter combinations it leaves undetermined.
//
// N is column-normalised first, N_s = D N D with D = diag(1 / sqrt(N_ii)),
// so that the test does not depend on units (m vs rad vs m^-2). N_s has unit
// diagonal and eigenvalues in [0, n_x]. An eigenvalue lambda_k with
// lambda_k / lambda_max < threshold marks the combination v_k (eigenvector of
// N_s, coefficients of the normalised parameters) as undetermined.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "robocal/status.h"

namespace robocal {

// Default threshold: with lambda_min / lambda_max = 1e-12 the normal equations
// lose 12 of double precision's ~16 digits along v_k (relative error
// ~ eps * cond(N_s) = 2e-16 * 1e12 = 2e-4), i.e. that combination is set by
// rounding rather than by the observations. Well-posed robot calibrations
// (random poses) give ratios around 1e-8..1e-4; exactly degenerate sets give
// rounding-level ratios (1e-14 and below).
constexpr double kDefaultDegeneracyThreshold = 1e-12;

struct NormalMatrixAnalysis {
  double relative_min_eigenvalue = 0.0;  // lambda_min / lambda_max of N_s
  // One text per undetermined combination, e.g.
  // "0.71*joint2.theta - 0.70*hand_eye.gamma"; empty when regular.
  std::vector<std::string> undetermined;
  Eigen::MatrixXd inverse;  // N^-1 (unscaled); empty when degenerate
};

// Analyses and, when regular, inverts the symmetric positive semidefinite
// normal matrix N; `names` label its rows.
NormalMatrixAnalysis AnalyseNormalMatrix(const Eigen::MatrixXd& N,
                                         const std::vector<std::string>& names,
                                         double threshold = kDefaultDegeneracyThreshold);

// "0.71*joint2.theta - 0.70*hand_eye.gamma": the coefficients of v with
// |v_i| >= 0.1 max |v|, largest first, at most `max_terms` of them.
std::string DescribeCombination(const Eigen::VectorXd& v, const std::vector<std::string>& names,
                                int max_terms = 6);

// The Status message for a degenerate analysis:
// "degenerate pose set: undetermined parameter combinations: A; B (smallest
//  relative eigenvalue 3e-17 < 1e-12)".
Status DegeneracyError(const NormalMatrixAnalysis& analysis, double threshold);

}  // namespace robocal
