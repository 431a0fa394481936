// The F (Fisher-Snedecor) distribution, for Gruen's significance test of a
// single parameter (docs/adjustment.md "Statistics"): T = x^2 / sigma_x^2 is
// compared with the quantile F(1 - alpha; 1, r), r = redundancy.
//
// Implemented from the regularized incomplete beta function
//   I_x(a, b) = B(x; a, b) / B(a, b)
// (continued fraction, modified Lentz) and, for an infinite second degree of
// freedom, the regularized lower incomplete gamma function P(a, x), because
// d1 * F(d1, inf) is chi^2(d1).
#pragma once

#include <limits>

namespace robocal {

constexpr double kInfiniteDegreesOfFreedom = std::numeric_limits<double>::infinity();

// I_x(a, b) for a, b > 0 and x in [0, 1].
double RegularizedIncompleteBeta(double a, double b, double x);

// P(a, x) = gamma(a, x) / Gamma(a) for a > 0, x >= 0.
double RegularizedLowerIncompleteGamma(double a, double x);

// CDF of F(d1, d2) at f >= 0: I_{d1 f / (d1 f + d2)}(d1/2, d2/2).
// d2 may be kInfiniteDegreesOfFreedom: P(d1/2, d1 f / 2).
double FDistributionCdf(double f, double d1, double d2);

// Upper tail 1 - CDF, computed without cancellation (the p-value of T).
double FDistributionUpperTail(double f, double d1, double d2);

// Quantile: the f with CDF(f) = probability, probability in (0, 1).
double FDistributionQuantile(double probability, double d1, double d2);

}  // namespace robocal
