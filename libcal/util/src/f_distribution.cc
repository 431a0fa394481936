#include "robocal/f_distribution.h"

#include <cmath>

#include "robocal/status.h"

namespace robocal {
namespace {

constexpr int kMaxTerms = 1000;
constexpr double kRelativeTolerance = 1e-15;
constexpr double kTiny = 1e-300;

// Continued fraction of I_x(a, b) (the even/odd terms d_2m, d_2m+1 of the
// classical expansion), evaluated with the modified Lentz method:
//   I_x(a,b) = x^a (1-x)^b / (a B(a,b)) * 1 / (1 + d1 / (1 + d2 / (1 + ...)))
//   d_2m   =  m (b - m) x / ((a + 2m - 1)(a + 2m))
//   d_2m+1 = -(a + m)(a + b + m) x / ((a + 2m)(a + 2m + 1))
// Converges quickly for x < (a + 1) / (a + b + 2).
double BetaContinuedFraction(double a, double b, double x) {
  double c = 1.0;
  double d = 1.0 - (a + b) * x / (a + 1.0);
  if (std::abs(d) < kTiny) d = kTiny;
  d = 1.0 / d;
  double fraction = d;
  for (int m = 1; m <= kMaxTerms; ++m) {
    const double two_m = 2.0 * m;
    const double even = m * (b - m) * x / ((a + two_m - 1.0) * (a + two_m));
    d = 1.0 + even * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1.0 + even / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    fraction *= d * c;
    const double odd = -(a + m) * (a + b + m) * x / ((a + two_m) * (a + two_m + 1.0));
    d = 1.0 + odd * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1.0 + odd / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double step = d * c;
    fraction *= step;
    if (std::abs(step - 1.0) < kRelativeTolerance) break;
  }
  return fraction;
}

// log of x^a (1-x)^b / B(a, b).
double LogBetaPrefactor(double a, double b, double x, double one_minus_x) {
  return std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) +
         b * std::log(one_minus_x);
}

// Series P(a, x) = e^-x x^a / Gamma(a+1) * sum_n x^n / ((a+1)...(a+n)), for x < a + 1.
double GammaSeries(double a, double x) {
  double term = 1.0 / a;
  double sum = term;
  for (int n = 1; n <= kMaxTerms; ++n) {
    term *= x / (a + n);
    sum += term;
    if (std::abs(term) < std::abs(sum) * kRelativeTolerance) break;
  }
  return sum * std::exp(-x + a * std::log(x) - std::lgamma(a));
}

// Continued fraction of Q(a, x) = 1 - P(a, x) (Legendre), for x >= a + 1:
//   Q = e^-x x^a / Gamma(a) * 1 / (x + 1 - a - 1(1-a) / (x + 3 - a - 2(2-a) / ...)).
double GammaContinuedFraction(double a, double x) {
  double b = x + 1.0 - a;
  double c = 1.0 / kTiny;
  double d = 1.0 / b;
  double fraction = d;
  for (int n = 1; n <= kMaxTerms; ++n) {
    const double an = -n * (n - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < kTiny) d = kTiny;
    c = b + an / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double step = d * c;
    fraction *= step;
    if (std::abs(step - 1.0) < kRelativeTolerance) break;
  }
  return std::exp(-x + a * std::log(x) - std::lgamma(a)) * fraction;
}

// I_x(a, b) given both x and 1 - x, each computed without cancellation by
// the caller (for F: x = d1 f / (d1 f + d2), 1 - x = d2 / (d1 f + d2)).
double RegularizedIncompleteBetaWithComplement(double a, double b, double x, double one_minus_x) {
  ROBOCAL_CHECK(a > 0.0 && b > 0.0, "a = " << a << ", b = " << b);
  ROBOCAL_CHECK(x >= 0.0 && x <= 1.0, "x = " << x);
  if (x == 0.0) return 0.0;
  if (one_minus_x == 0.0) return 1.0;
  // Symmetry I_x(a, b) = 1 - I_{1-x}(b, a) keeps the fraction in its fast region.
  if (x < (a + 1.0) / (a + b + 2.0)) {
    return std::exp(LogBetaPrefactor(a, b, x, one_minus_x)) * BetaContinuedFraction(a, b, x) / a;
  }
  return 1.0 - std::exp(LogBetaPrefactor(b, a, one_minus_x, x)) *
                   BetaContinuedFraction(b, a, one_minus_x) / b;
}

void CheckDegreesOfFreedom(double d1, double d2) {
  ROBOCAL_CHECK(d1 > 0.0 && std::isfinite(d1), "d1 = " << d1);
  ROBOCAL_CHECK(d2 > 0.0, "d2 = " << d2);
}

}  // namespace

double RegularizedIncompleteBeta(double a, double b, double x) {
  return RegularizedIncompleteBetaWithComplement(a, b, x, 1.0 - x);
}

double RegularizedLowerIncompleteGamma(double a, double x) {
  ROBOCAL_CHECK(a > 0.0 && x >= 0.0, "a = " << a << ", x = " << x);
  if (x == 0.0) return 0.0;
  if (x < a + 1.0) return GammaSeries(a, x);
  return 1.0 - GammaContinuedFraction(a, x);
}

double FDistributionCdf(double f, double d1, double d2) {
  CheckDegreesOfFreedom(d1, d2);
  if (f <= 0.0) return 0.0;
  if (std::isinf(d2)) return RegularizedLowerIncompleteGamma(0.5 * d1, 0.5 * d1 * f);
  return RegularizedIncompleteBetaWithComplement(0.5 * d1, 0.5 * d2, d1 * f / (d1 * f + d2),
                                                 d2 / (d1 * f + d2));
}

double FDistributionUpperTail(double f, double d1, double d2) {
  CheckDegreesOfFreedom(d1, d2);
  if (f <= 0.0) return 1.0;
  if (std::isinf(d2)) {
    const double a = 0.5 * d1, x = 0.5 * d1 * f;
    return x < a + 1.0 ? 1.0 - GammaSeries(a, x) : GammaContinuedFraction(a, x);
  }
  // 1 - I_z(d1/2, d2/2) = I_{1-z}(d2/2, d1/2), with 1 - z = d2 / (d1 f + d2).
  return RegularizedIncompleteBetaWithComplement(0.5 * d2, 0.5 * d1, d2 / (d1 * f + d2),
                                                 d1 * f / (d1 * f + d2));
}

double FDistributionQuantile(double probability, double d1, double d2) {
  CheckDegreesOfFreedom(d1, d2);
  ROBOCAL_CHECK(probability > 0.0 && probability < 1.0, "probability = " << probability);
  // Bracket, then bisect on the monotone CDF (robust; ~100 halvings reach
  // the double resolution of f).
  double low = 0.0, high = 1.0;
  while (FDistributionCdf(high, d1, d2) < probability) {
    low = high;
    high *= 2.0;
    ROBOCAL_CHECK(high < 1e300, "quantile bracket overflow");
  }
  for (int i = 0; i < 200 && high - low > 1e-14 * high; ++i) {
    const double middle = 0.5 * (low + high);
    if (FDistributionCdf(middle, d1, d2) < probability) {
      low = middle;
    } else {
      high = middle;
    }
  }
  return 0.5 * (low + high);
}

}  // namespace robocal
