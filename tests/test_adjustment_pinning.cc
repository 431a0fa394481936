// Pins the statistics of the Gauss-Markov adjustment (paper Section 5.3,
// eqs. 26-27; NOTES.md "Estimation and statistics") through the public API
// only: Calibrate(), CalibrationResult, SystemState's named values and the
// sensor's Project(). Exact identities first (sigma0^2 r = v^T P v,
// C_xx = sigma0^2 N^-1 with N from our own central differences, Gruen's T),
// then their statistical meaning at noise levels other than 1 px and at low
// redundancy (issue 7 item 7). Seeds are fixed and printed.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "support/synthetic_scene.h"
#include "robocal/adjustment_statistics.h"
#include "robocal/calibration.h"
#include "robocal/f_distribution.h"
#include "robocal/system_state.h"
#include "support/gradient_check.h"

namespace robocal {
namespace {

// The captures with Gaussian pixel noise sigma_k = noise_px / sqrt(w_k)
// added, w_k the capture's weights (1 when it has none).
std::vector<CaptureObservations> NoisyCaptures(const std::vector<CaptureObservations>& clean,
                                               double noise_px, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<CaptureObservations> captures = clean;
  for (CaptureObservations& capture : captures) {
    for (size_t k = 0; k < capture.points.size(); ++k) {
      const double w = capture.weights.empty() ? 1.0 : capture.weights[k];
      capture.points[k].p_i += noise_px / std::sqrt(w) * Eigen::Vector2d(gauss(rng), gauss(rng));
    }
  }
  return captures;
}

// v^T P v from the reported residuals (f(x^) - l, unweighted) and the input's
// weights P_ll = diag(w), both coordinates of a point sharing its weight.
double WeightedSquareSum(const CalibrationResult& result, const CalibrationProblemInput& input) {
  double sum = 0.0;
  for (const ObservationResidual& r : result.residuals) {
    const CaptureObservations& capture = input.captures.at(r.capture);
    double w = 1.0;
    if (!capture.weights.empty()) {
      bool found = false;
      for (size_t k = 0; k < capture.points.size(); ++k) {
        if (capture.points[k].id == r.point_id) {
          w = capture.weights[k];
          found = true;
        }
      }
      EXPECT_TRUE(found) << "residual of capture " << r.capture << " point " << r.point_id;
    }
    sum += w * (r.dx_px * r.dx_px + r.dy_px * r.dy_px);
  }
  return sum;
}

const ParameterEstimate* FindEstimate(const CalibrationResult& result, const std::string& name) {
  for (const ParameterEstimate& p : result.parameters) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

// ---------------------------------------------------------------------------
// Exact identities.

// sigma0^2 r = v^T P v (eq. 26) with r = n_l - n_x, for unit and for
// non-unit weights; v and P are taken from the result and the input, not
// from the adjustment's own sums.
void ExpectVarianceFactorIdentity(const CalibrationProblemInput& input, const char* what) {
  const StatusOr<CalibrationResult> result = Calibrate(input, CalibrationOptions());
  ASSERT_TRUE(result.ok()) << result.message();
  const double vtpv = WeightedSquareSum(*result, input);
  std::printf("[ %-8s ] n_l %d, n_x %d, r %d, sigma0 %.6f, v^T P v %.6f\n", what,
              result->num_observations, result->num_unknowns, result->redundancy, result->sigma0,
              vtpv);
  EXPECT_EQ(result->num_observations, 2 * static_cast<int>(result->residuals.size()));
  EXPECT_EQ(result->num_unknowns, static_cast<int>(input.estimated.size()));
  EXPECT_EQ(result->num_unknowns, static_cast<int>(result->estimated_names.size()));
  EXPECT_EQ(result->redundancy, result->num_observations - result->num_unknowns);
  ASSERT_GT(vtpv, 0.0);
  EXPECT_NEAR(result->sigma0 * result->sigma0 * result->redundancy / vtpv, 1.0, 1e-9);
  EXPECT_NEAR(VarianceFactorSigma0(vtpv, result->redundancy), result->sigma0, 1e-9 * result->sigma0);
}

TEST(AdjustmentIdentities, Sigma0SquaredTimesRedundancyIsVtPvWithUnitWeights) {
  testing::SceneOptions options;
  options.seed = 31;
  options.poses_per_station = 10;
  options.noise_px = 0.7;
  std::printf("[ seed     ] scene %llu, start 131\n", static_cast<unsigned long long>(options.seed));
  const testing::SyntheticScene scene = testing::MakeSyntheticScene(options);
  ExpectVarianceFactorIdentity(testing::InputFor(scene, testing::PerturbedStart(scene, 0.005, 0.02, 131)),
                               "unit w");
}

TEST(AdjustmentIdentities, Sigma0SquaredTimesRedundancyIsVtPvWithNonUnitWeights) {
  testing::SceneOptions options;
  options.seed = 32;
  options.poses_per_station = 10;
  std::printf("[ seed     ] scene %llu, weights 132, noise 133, start 134\n",
              static_cast<unsigned long long>(options.seed));
  testing::SyntheticScene scene = testing::MakeSyntheticScene(options);
  std::mt19937_64 rng(132);
  std::uniform_real_distribution<double> log_weight(std::log(0.25), std::log(4.0));
  for (CaptureObservations& capture : scene.captures) {
    for (size_t k = 0; k < capture.points.size(); ++k) {
      capture.weights.push_back(std::exp(log_weight(rng)));
    }
  }
  scene.captures = NoisyCaptures(scene.captures, 0.6, 133);
  ExpectVarianceFactorIdentity(testing::InputFor(scene, testing::PerturbedStart(scene, 0.005, 0.02, 134)),
                               "weighted");
}

// The weighted residuals sqrt(w) (f(x) - l) of all observed points, computed
// here from the named values, the forward kinematics and the sensor's
// Project(); x holds the estimated parameters in `names` order.
class Reprojection {
 public:
  Reprojection(const CalibrationProblemInput& input, const SystemState& at,
               std::vector<std::string> names)
      : input_(input), state_(at), names_(std::move(names)) {
    for (const ControlPoint& point : input.control_points) p_w_[point.id] = point.p_w;
  }

  Eigen::VectorXd Values() const {
    Eigen::VectorXd x(static_cast<Eigen::Index>(names_.size()));
    for (size_t k = 0; k < names_.size(); ++k) x(k) = GetNamedValue(names_[k], state_).value();
    return x;
  }

  // Unweighted residuals too, when `unweighted` is not null.
  bool operator()(const Eigen::VectorXd& x, Eigen::VectorXd* weighted,
                  std::vector<Eigen::Vector2d>* unweighted = nullptr) const {
    SystemState s = state_;
    for (size_t k = 0; k < names_.size(); ++k) {
      if (!SetNamedValue(names_[k], x(k), &s).ok()) return false;
    }
    std::vector<double> rows;
    if (unweighted != nullptr) unweighted->clear();
    for (const CaptureObservations& capture : input_.captures) {
      const Rigid3d T_s_w = s.T_s_t() * s.T_b_t(*capture.joints).Inverse() * s.T_b_w(capture.station);
      for (size_t k = 0; k < capture.points.size(); ++k) {
        Eigen::Vector2d pixel;
        if (!input_.sensor->Project(s.intrinsics.data(), T_s_w * p_w_.at(capture.points[k].id),
                                    &pixel, nullptr, nullptr)) {
          return false;
        }
        const Eigen::Vector2d v = pixel - capture.points[k].p_i;
        const double sqrt_w = capture.weights.empty() ? 1.0 : std::sqrt(capture.weights[k]);
        rows.push_back(sqrt_w * v.x());
        rows.push_back(sqrt_w * v.y());
        if (unweighted != nullptr) unweighted->push_back(v);
      }
    }
    *weighted = Eigen::Map<Eigen::VectorXd>(rows.data(), static_cast<Eigen::Index>(rows.size()));
    return true;
  }

  // Central-difference steps: 1e-6 (m, rad) for joints and poses, 1e-6
  // relative for the interior orientation (c, kappa, sx, cx, cy span 1e-6..1e3).
  Eigen::VectorXd Steps(const Eigen::VectorXd& x) const {
    Eigen::VectorXd steps(x.size());
    for (Eigen::Index k = 0; k < x.size(); ++k) {
      const bool camera = names_[static_cast<size_t>(k)].rfind("camera.", 0) == 0;
      steps(k) = camera ? 1e-6 * std::max(std::abs(x(k)), 1e-12) : 1e-6;
    }
    return steps;
  }

 private:
  const CalibrationProblemInput& input_;
  SystemState state_;
  std::vector<std::string> names_;
  std::map<int, Eigen::Vector3d> p_w_;
};

// C_xx = sigma0^2 (A^T P A)^-1 (eq. 27) with A from our own central
// differences of the reprojection at x^, over the estimated parameters.
// Noise 0.4 px and non-unit weights, so that sigma0 != 1 and P != I matter.
// Compared in the scale of the standard deviations:
//   |C_ij - C~_ij| <= 1e-5 sqrt(C~_ii C~_jj).
TEST(AdjustmentIdentities, CovarianceIsSigma0SquaredTimesInverseOfCentralDifferenceNormalMatrix) {
  testing::SceneOptions options;
  options.seed = 33;
  options.poses_per_station = 8;
  std::printf("[ seed     ] scene %llu, weights 135, noise 136, start 137\n",
              static_cast<unsigned long long>(options.seed));
  testing::SyntheticScene scene = testing::MakeSyntheticScene(options);
  std::mt19937_64 rng(135);
  std::uniform_real_distribution<double> weight(0.5, 2.0);
  for (CaptureObservations& capture : scene.captures) {
    for (size_t k = 0; k < capture.points.size(); ++k) capture.weights.push_back(weight(rng));
  }
  scene.captures = NoisyCaptures(scene.captures, 0.4, 136);
  const CalibrationProblemInput input =
      testing::InputFor(scene, testing::PerturbedStart(scene, 0.005, 0.02, 137));
  const StatusOr<CalibrationResult> result = Calibrate(input, CalibrationOptions());
  ASSERT_TRUE(result.ok()) << result.message();
  ASSERT_TRUE(result->converged) << result->solver_message;

  const Reprojection reprojection(input, result->state, result->estimated_names);
  const Eigen::VectorXd x_hat = reprojection.Values();
  Eigen::VectorXd v_weighted;
  std::vector<Eigen::Vector2d> v;
  ASSERT_TRUE(reprojection(x_hat, &v_weighted, &v));
  // Our residuals at x^ are the reported ones (f(x^) - l, in the same order).
  ASSERT_EQ(v.size(), result->residuals.size());
  double largest_difference = 0.0;
  for (size_t k = 0; k < v.size(); ++k) {
    largest_difference = std::max(
        largest_difference, (v[k] - Eigen::Vector2d(result->residuals[k].dx_px,
                                                    result->residuals[k].dy_px)).norm());
  }
  EXPECT_LT(largest_difference, 1e-9);
  // And so is sigma0.
  EXPECT_NEAR(std::sqrt(v_weighted.squaredNorm() / result->redundancy), result->sigma0,
              1e-9 * result->sigma0);

  Eigen::MatrixXd A;
  const auto f = [&reprojection](const Eigen::VectorXd& x, Eigen::VectorXd* value) {
    return reprojection(x, value);
  };
  ASSERT_TRUE(testing::NumericJacobian(f, x_hat, reprojection.Steps(x_hat), &A));
  const Eigen::MatrixXd N = A.transpose() * A;  // the rows carry sqrt(w): A^T P A
  const Eigen::MatrixXd C_fd = result->sigma0 * result->sigma0 * N.ldlt().solve(
                                   Eigen::MatrixXd::Identity(N.rows(), N.cols()));
  ASSERT_EQ(result->covariance.rows(), C_fd.rows());
  ASSERT_EQ(result->covariance.cols(), C_fd.cols());
  double worst = 0.0, worst_diagonal = 0.0;
  for (Eigen::Index i = 0; i < C_fd.rows(); ++i) {
    for (Eigen::Index j = 0; j < C_fd.cols(); ++j) {
      const double scale = std::sqrt(C_fd(i, i) * C_fd(j, j));
      ASSERT_GT(scale, 0.0);
      const double error = std::abs(result->covariance(i, j) - C_fd(i, j)) / scale;
      worst = std::max(worst, error);
      EXPECT_LE(error, 1e-5) << result->estimated_names[i] << " x " << result->estimated_names[j];
    }
    worst_diagonal = std::max(worst_diagonal, std::abs(result->covariance(i, i) / C_fd(i, i) - 1.0));
  }
  std::printf("[ result   ] sigma0 %.4f, n_x %d, lambda_min/lambda_max %.2g, largest scaled "
              "|C - sigma0^2 N^-1| %.2e (diagonal %.2e)\n",
              result->sigma0, result->num_unknowns, result->smallest_relative_eigenvalue, worst,
              worst_diagonal);
  // The reported std are the square roots of the diagonal.
  for (size_t k = 0; k < result->estimated_names.size(); ++k) {
    const ParameterEstimate* p = FindEstimate(*result, result->estimated_names[k]);
    ASSERT_NE(p, nullptr);
    EXPECT_NEAR(p->std, std::sqrt(C_fd(k, k)), 1e-5 * std::sqrt(C_fd(k, k))) << p->name;
  }
}

// Gruen's test per parameter: T = x^2 / sigma_x^2 exactly, its p-value, and
// significant == T > F(1 - alpha; 1, r) for the default alpha = 0.01 and for
// alpha = 0.05; highly_significant == T > F(0.999; 1, r). The offsets are
// small (0.3 x Table 1) so that both significant and insignificant ones occur.
TEST(AdjustmentIdentities, GruenTestIsValueSquaredOverVarianceAgainstTheFQuantile) {
  testing::SceneOptions options;
  options.seed = 34;
  options.poses_per_station = 12;
  options.noise_px = 0.5;
  options.offset_factor = 0.3;
  std::printf("[ seed     ] scene %llu, start 138\n", static_cast<unsigned long long>(options.seed));
  const testing::SyntheticScene scene = testing::MakeSyntheticScene(options);
  const CalibrationProblemInput input =
      testing::InputFor(scene, testing::PerturbedStart(scene, 0.005, 0.02, 138));
  for (const double alpha : {0.01, 0.05}) {
    CalibrationOptions calibration_options;
    calibration_options.significance_alpha = alpha;
    const StatusOr<CalibrationResult> result = Calibrate(input, calibration_options);
    ASSERT_TRUE(result.ok()) << result.message();
    const double r = result->redundancy;
    const double threshold = FDistributionQuantile(1.0 - alpha, 1.0, r);
    const double threshold_001 = FDistributionQuantile(0.999, 1.0, r);
    EXPECT_EQ(result->F_threshold_alpha_01, FDistributionQuantile(0.99, 1.0, r));
    EXPECT_EQ(result->F_threshold_alpha_001, threshold_001);
    int significant = 0, insignificant = 0, estimated = 0;
    for (const ParameterEstimate& p : result->parameters) {
      if (!p.estimated) {
        EXPECT_TRUE(std::isnan(p.T)) << p.name;
        EXPECT_EQ(p.std, 0.0) << p.name;
        EXPECT_FALSE(p.significant) << p.name;
        continue;
      }
      ++estimated;
      ASSERT_GT(p.std, 0.0) << p.name;
      EXPECT_NEAR(p.T / (p.value * p.value / (p.std * p.std)), 1.0, 1e-12) << p.name;
      EXPECT_NEAR(p.p_value, FDistributionUpperTail(p.T, 1.0, r), 1e-12) << p.name;
      EXPECT_EQ(p.significant, p.T > threshold) << p.name << " T " << p.T << " alpha " << alpha;
      EXPECT_EQ(p.highly_significant, p.T > threshold_001) << p.name << " T " << p.T;
      (p.significant ? significant : insignificant) += 1;
    }
    std::printf("[ alpha %.2f] r %d, F(1 - alpha; 1, r) = %.4f: %d significant, %d not\n", alpha,
                result->redundancy, threshold, significant, insignificant);
    EXPECT_EQ(estimated, result->num_unknowns);
    // Both outcomes occur, so that the comparison above is not vacuous.
    EXPECT_GT(significant, 0);
    EXPECT_GT(insignificant, 0);
  }
}

// ---------------------------------------------------------------------------
// Statistics at noise levels other than 1 px.

// One geometry, one noise pattern, scaled to 0.3 px and to 3 px: sigma0
// follows the noise, every reported std scales by 10, T of a clearly
// non-zero parameter by 1/100, and significance follows T.
TEST(AdjustmentNoiseLevels, StdScalesWithTheNoiseFrom0_3To3Px) {
  testing::SceneOptions options;
  options.seed = 41;
  options.poses_per_station = 12;
  std::printf("[ seed     ] scene %llu, noise pattern 141, start 142\n",
              static_cast<unsigned long long>(options.seed));
  const testing::SyntheticScene scene = testing::MakeSyntheticScene(options);
  const SystemState start = testing::PerturbedStart(scene, 0.005, 0.02, 142);
  std::map<double, CalibrationResult> results;
  for (const double noise : {0.3, 3.0}) {
    CalibrationProblemInput input = testing::InputFor(scene, start);
    input.captures = NoisyCaptures(scene.captures, noise, 141);
    StatusOr<CalibrationResult> result = Calibrate(input, CalibrationOptions());
    ASSERT_TRUE(result.ok()) << "noise " << noise << ": " << result.message();
    std::printf("[ noise %.1f ] sigma0 %.4f px, r %d\n", noise, result->sigma0, result->redundancy);
    EXPECT_NEAR(result->sigma0 / noise, 1.0, 0.06) << "noise " << noise;
    for (const ParameterEstimate& p : result->parameters) {
      if (p.estimated) {
        EXPECT_EQ(p.significant, p.T > result->F_threshold_alpha_01) << p.name;
      }
    }
    results[noise] = std::move(result).value();
  }
  const CalibrationResult& low = results.at(0.3);
  const CalibrationResult& high = results.at(3.0);
  EXPECT_NEAR(high.sigma0 / low.sigma0, 10.0, 0.1);
  int clearly_nonzero = 0, significant_low = 0, significant_high = 0;
  double smallest_ratio = 1e300, largest_ratio = 0.0;
  for (size_t k = 0; k < low.parameters.size(); ++k) {
    const ParameterEstimate& a = low.parameters[k];
    const ParameterEstimate& b = high.parameters[k];
    ASSERT_EQ(a.name, b.name);
    if (!a.estimated) continue;
    const double ratio = b.std / a.std;
    smallest_ratio = std::min(smallest_ratio, ratio);
    largest_ratio = std::max(largest_ratio, ratio);
    EXPECT_NEAR(ratio, 10.0, 0.5) << a.name;
    significant_low += a.significant;
    significant_high += b.significant;
    // A parameter far from zero at either noise: T falls by the noise ratio squared.
    const double truth = GetNamedValue(a.name, scene.truth).value();
    if (std::abs(truth) > 20.0 * b.std) {
      ++clearly_nonzero;
      EXPECT_NEAR(a.T / b.T, 100.0, 25.0) << a.name;
      EXPECT_TRUE(a.significant && b.significant) << a.name;
    }
  }
  std::printf("[ result   ] std(3 px) / std(0.3 px) in [%.3f, %.3f]; significant: %d at 0.3 px, "
              "%d at 3 px; %d clearly non-zero\n",
              smallest_ratio, largest_ratio, significant_low, significant_high, clearly_nonzero);
  EXPECT_GE(clearly_nonzero, 5);
  // Ten times the noise makes some offsets indistinguishable from zero.
  EXPECT_GT(significant_low, significant_high);
}

// Parameters whose true value is 0 (a scene without kinematic errors; the
// default offsets are estimated): under H0 T follows F(1, r), so it exceeds
// F(0.99; 1, r) in about 1 % of the cases and its mean is about 1. One
// geometry, 0.3 px noise, noise seeds 201..230.
TEST(AdjustmentNoiseLevels, GruenTestOfZeroOffsetsIsRarelySignificant) {
  testing::SceneOptions options;
  options.seed = 42;
  options.poses_per_station = 12;
  options.offset_factor = 0.0;
  const double noise = 0.3;
  std::printf("[ seed     ] scene %llu, noise %.1f px, noise seeds 201..230, start 143\n",
              static_cast<unsigned long long>(options.seed), noise);
  const testing::SyntheticScene scene = testing::MakeSyntheticScene(options);
  const SystemState start = testing::PerturbedStart(scene, 0.005, 0.02, 143);
  int samples = 0, significant = 0;
  double sum_T = 0.0;
  for (std::uint64_t seed = 201; seed <= 230; ++seed) {
    CalibrationProblemInput input = testing::InputFor(scene, start);
    input.captures = NoisyCaptures(scene.captures, noise, seed);
    const StatusOr<CalibrationResult> result = Calibrate(input, CalibrationOptions());
    ASSERT_TRUE(result.ok()) << "seed " << seed << ": " << result.message();
    for (const ParameterEstimate& p : result->parameters) {
      if (!p.estimated || p.name.rfind("joint", 0) != 0) continue;
      ASSERT_EQ(GetNamedValue(p.name, scene.truth).value(), 0.0) << p.name;
      ++samples;
      sum_T += p.T;
      significant += p.significant;
    }
  }
  const double mean_T = sum_T / samples;
  const double fraction = static_cast<double>(significant) / samples;
  std::printf("[ result   ] %d zero offsets: mean T %.3f (expected ~1), significant %.1f %% "
              "(expected ~1 %%)\n",
              samples, mean_T, 100.0 * fraction);
  EXPECT_EQ(samples, 30 * 18);
  EXPECT_LE(fraction, 0.05);
  EXPECT_GT(mean_T, 0.6);
  EXPECT_LT(mean_T, 1.6);
}

// ---------------------------------------------------------------------------
// Low redundancy: the hand-eye and world-base poses (n_x = 12) from three
// captures with only a few points each, camera and kinematics fixed at the
// truth. sigma0^2 = v^T P v / (n_l - n_x) is unbiased: its mean over many
// noise seeds is the noise variance (with n_l in the denominator it would be
// (n_l - n_x) / n_l of it: 0.5 at r = 12). The F thresholds are those of r.

struct LowRedundancyCase {
  int points_per_capture;
  int expected_redundancy;
  double noise_px;
};

void ExpectUnbiasedVarianceFactor(const LowRedundancyCase& c) {
  testing::SceneOptions options;
  options.seed = 43;
  options.poses_per_station = 3;
  const testing::SyntheticScene scene = testing::MakeSyntheticScene(options);
  ASSERT_EQ(scene.captures.size(), 3u);
  testing::SyntheticScene small = scene;
  small.estimated.clear();
  for (const std::string& name : scene.estimated) {
    if (name.rfind("hand_eye.", 0) == 0 || name.rfind("world_base[", 0) == 0) {
      small.estimated.push_back(name);
    }
  }
  ASSERT_EQ(small.estimated.size(), 12u);
  // Points spread over the plate: farthest-point sampling of each capture's
  // visible points, from its first one.
  for (CaptureObservations& capture : small.captures) {
    std::vector<ImagePoint> chosen = {capture.points.front()};
    while (static_cast<int>(chosen.size()) < c.points_per_capture) {
      const ImagePoint* farthest = nullptr;
      double farthest_distance = -1.0;
      for (const ImagePoint& candidate : capture.points) {
        double distance = 1e300;
        for (const ImagePoint& p : chosen) {
          distance = std::min(distance, (scene.control_points[candidate.id].p_w -
                                         scene.control_points[p.id].p_w).norm());
        }
        if (distance > farthest_distance) {
          farthest_distance = distance;
          farthest = &candidate;
        }
      }
      chosen.push_back(*farthest);
    }
    capture.points = chosen;
  }
  constexpr int kSeeds = 300;
  std::printf("[ seed     ] scene %llu, %d points per capture, noise %.1f px, seeds 1000..%d\n",
              static_cast<unsigned long long>(options.seed), c.points_per_capture, c.noise_px,
              1000 + kSeeds - 1);
  const double F01 = FDistributionQuantile(0.99, 1.0, c.expected_redundancy);
  const double F001 = FDistributionQuantile(0.999, 1.0, c.expected_redundancy);
  EXPECT_GT(F01, FDistributionQuantile(0.01, 1.0, c.expected_redundancy));
  EXPECT_GT(F001, F01);
  // Low redundancy: above the large-r values 6.63 and 10.83 (NOTES.md).
  EXPECT_GT(F01, 6.7);
  EXPECT_GT(F001, 10.9);
  double sum_ratio = 0.0;
  for (int seed = 1000; seed < 1000 + kSeeds; ++seed) {
    CalibrationProblemInput input = testing::InputFor(small, small.truth);
    input.captures = NoisyCaptures(small.captures, c.noise_px, static_cast<std::uint64_t>(seed));
    const StatusOr<CalibrationResult> result = Calibrate(input, CalibrationOptions());
    ASSERT_TRUE(result.ok()) << "seed " << seed << ": " << result.message();
    ASSERT_EQ(result->redundancy, c.expected_redundancy) << "seed " << seed;
    ASSERT_EQ(result->num_observations, 2 * 3 * c.points_per_capture);
    if (seed == 1000) {
      std::printf("[ r = %-4d ] F(0.99; 1, r) = %.4f, F(0.999; 1, r) = %.4f\n",
                  result->redundancy, F01, F001);
      EXPECT_EQ(result->F_threshold_alpha_01, F01);
      EXPECT_EQ(result->F_threshold_alpha_001, F001);
    }
    for (const ParameterEstimate& p : result->parameters) {
      if (!p.estimated) continue;
      EXPECT_EQ(p.significant, p.T > F01) << p.name << " seed " << seed;
      EXPECT_EQ(p.highly_significant, p.T > F001) << p.name << " seed " << seed;
    }
    sum_ratio += result->sigma0 * result->sigma0 / (c.noise_px * c.noise_px);
  }
  // sigma0^2 / noise^2 ~ chi^2(r) / r: standard error of the mean sqrt(2 / r / kSeeds).
  const double mean_ratio = sum_ratio / kSeeds;
  const double standard_error = std::sqrt(2.0 / c.expected_redundancy / kSeeds);
  std::printf("[ result   ] r %d: mean sigma0^2 / noise^2 = %.4f (standard error %.4f)\n",
              c.expected_redundancy, mean_ratio, standard_error);
  EXPECT_NEAR(mean_ratio, 1.0, 4.0 * standard_error);
}

TEST(AdjustmentLowRedundancy, Sigma0SquaredIsUnbiasedAtR12) {
  ExpectUnbiasedVarianceFactor({4, 3 * 2 * 4 - 12, 0.3});
}

TEST(AdjustmentLowRedundancy, Sigma0SquaredIsUnbiasedAtR30) {
  ExpectUnbiasedVarianceFactor({7, 3 * 2 * 7 - 12, 3.0});
}

}  // namespace
}  // namespace robocal
