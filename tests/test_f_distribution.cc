#include "robocal/f_distribution.h"

#include <cmath>

#include <gtest/gtest.h>

namespace robocal {
namespace {

// Reference quantiles from printed statistical tables (chi^2(1) and F tables).
TEST(FDistribution, QuantilesMatchTables) {
  EXPECT_NEAR(FDistributionQuantile(0.99, 1, kInfiniteDegreesOfFreedom), 6.6349, 1e-3);
  EXPECT_NEAR(FDistributionQuantile(0.999, 1, kInfiniteDegreesOfFreedom), 10.828, 1e-3);
  EXPECT_NEAR(FDistributionQuantile(0.95, 1, 10), 4.9646, 1e-3);
  EXPECT_NEAR(FDistributionQuantile(0.99, 1, 10), 10.044, 1e-3);
  EXPECT_NEAR(FDistributionQuantile(0.95, 5, 10), 3.3258, 1e-3);
  EXPECT_NEAR(FDistributionQuantile(0.95, 1, 1), 161.45, 1e-2);
}

TEST(FDistribution, LargeFiniteRedundancyApproachesInfiniteLimit) {
  const double finite = FDistributionQuantile(0.99, 1, 1e7);
  const double infinite = FDistributionQuantile(0.99, 1, kInfiniteDegreesOfFreedom);
  EXPECT_NEAR(finite, infinite, 1e-4);
}

TEST(FDistribution, CdfClosedForms) {
  // F(1, 1) is the square of a Cauchy variable: CDF(f) = (2/pi) atan(sqrt(f)).
  for (double f : {0.01, 0.3, 1.0, 4.0, 100.0}) {
    EXPECT_NEAR(FDistributionCdf(f, 1, 1), 2.0 / M_PI * std::atan(std::sqrt(f)), 1e-13) << f;
  }
  // F(2, 2): CDF(f) = f / (1 + f).
  for (double f : {0.01, 0.3, 1.0, 4.0, 100.0}) {
    EXPECT_NEAR(FDistributionCdf(f, 2, 2), f / (1.0 + f), 1e-13) << f;
  }
  // chi^2(1): CDF(f) = erf(sqrt(f / 2)).
  for (double f : {0.01, 0.3, 1.0, 4.0, 30.0}) {
    EXPECT_NEAR(FDistributionCdf(f, 1, kInfiniteDegreesOfFreedom), std::erf(std::sqrt(f / 2.0)),
                1e-13) << f;
  }
}

TEST(FDistribution, UpperTailIsComplementWithoutCancellation) {
  for (double d2 : {3.0, 50.0, 1e4, kInfiniteDegreesOfFreedom}) {
    for (double f : {0.5, 2.0, 8.0}) {
      EXPECT_NEAR(FDistributionCdf(f, 1, d2) + FDistributionUpperTail(f, 1, d2), 1.0, 1e-13)
          << "d2 " << d2 << " f " << f;
    }
  }
  // Far tail of chi^2(1): P(X > 100) = erfc(sqrt(50)) ~ 1.5e-23, not 0.
  const double tail = FDistributionUpperTail(100.0, 1, kInfiniteDegreesOfFreedom);
  EXPECT_NEAR(tail / std::erfc(std::sqrt(50.0)), 1.0, 1e-9);
}

TEST(FDistribution, QuantileInvertsCdf) {
  for (double d2 : {2.0, 17.0, 1000.0, kInfiniteDegreesOfFreedom}) {
    for (double p : {0.05, 0.5, 0.9, 0.999}) {
      const double f = FDistributionQuantile(p, 1, d2);
      EXPECT_NEAR(FDistributionCdf(f, 1, d2), p, 1e-12) << "d2 " << d2 << " p " << p;
    }
  }
}

TEST(FDistribution, IncompleteBetaSymmetry) {
  EXPECT_NEAR(RegularizedIncompleteBeta(2, 2, 0.5), 0.5, 1e-15);
  EXPECT_NEAR(RegularizedIncompleteBeta(3.5, 1.2, 0.3) + RegularizedIncompleteBeta(1.2, 3.5, 0.7),
              1.0, 1e-14);
  // I_x(1, b) = 1 - (1 - x)^b.
  EXPECT_NEAR(RegularizedIncompleteBeta(1, 4.5, 0.2), 1.0 - std::pow(0.8, 4.5), 1e-14);
}

}  // namespace
}  // namespace robocal
