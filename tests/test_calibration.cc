#include "robocal/calibration.h"

#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "support/parameter_errors.h"
#include "support/synthetic_scene.h"

namespace robocal {
namespace {

using testing::MaxParameterError;

TEST(Calibration, NoiseFreeRecoversTruth) {
  for (std::uint64_t seed : {1u, 2u}) {
    testing::SceneOptions options;
    options.seed = seed;
    options.num_stations = 2;
    options.poses_per_station = 12;
    const testing::SyntheticScene scene = testing::MakeSyntheticScene(options);
    ASSERT_EQ(scene.captures.size(), 24u) << "seed " << seed;
    const SystemState start = testing::PerturbedStart(scene, 0.005, 0.02, seed + 100);
    const StatusOr<CalibrationResult> result =
        Calibrate(testing::InputFor(scene, start), CalibrationOptions());
    ASSERT_TRUE(result.ok()) << result.message();
    std::string worst;
    const double error = MaxParameterError(*result, scene.truth, &worst);
    std::printf("seed %llu: n_x %d, r %d, iterations %d, rms %.3g px, max error %.3g (%s), "
                "lambda_min/lambda_max %.2g, %s; %s\n",
                static_cast<unsigned long long>(seed), result->num_unknowns, result->redundancy,
                result->iterations, result->rms_px, error, worst.c_str(),
                result->smallest_relative_eigenvalue, result->linear_solver.c_str(),
                result->solver_message.c_str());
    EXPECT_EQ(result->num_unknowns, 18 + 6 + 12 + 5);
    EXPECT_LT(error, 1e-9) << worst;
    EXPECT_LT(result->rms_px, 1e-6);
    EXPECT_TRUE(result->converged) << result->solver_message;
    EXPECT_EQ(result->redundancy, result->num_observations - result->num_unknowns);
    EXPECT_EQ(static_cast<int>(result->residuals.size()) * 2, result->num_observations);
  }
}

TEST(Calibration, HandEyeOnlyRecoversTruth) {
  testing::SceneOptions options;
  options.seed = 3;
  options.num_stations = 1;
  options.poses_per_station = 10;
  options.hand_eye_only = true;
  const testing::SyntheticScene scene = testing::MakeSyntheticScene(options);
  const SystemState start = testing::PerturbedStart(scene, 0.01, 0.03, 7);
  const StatusOr<CalibrationResult> result = Calibrate(testing::InputFor(scene, start), CalibrationOptions());
  ASSERT_TRUE(result.ok()) << result.message();
  std::string worst;
  const double error = MaxParameterError(*result, scene.truth, &worst);
  std::printf("hand-eye only: n_x %d, iterations %d, rms %.3g px, max error %.3g (%s)\n",
              result->num_unknowns, result->iterations, result->rms_px, error, worst.c_str());
  EXPECT_EQ(result->num_unknowns, 6 + 6 + 5);
  EXPECT_LT(error, 1e-9) << worst;
  EXPECT_LT(result->rms_px, 1e-6);
  // The kinematics are not touched.
  for (const ParameterEstimate& p : result->parameters) {
    if (p.name.rfind("joint", 0) == 0) {
      EXPECT_FALSE(p.estimated) << p.name;
    }
  }
}

TEST(Calibration, HandEyeOnlyRefusesKinematicParameters) {
  testing::SceneOptions options;
  options.poses_per_station = 3;
  options.hand_eye_only = true;
  const testing::SyntheticScene scene = testing::MakeSyntheticScene(options);
  CalibrationProblemInput input = testing::InputFor(scene, scene.truth);
  input.estimated.push_back("joint2.theta");
  const StatusOr<CalibrationResult> result = Calibrate(input, CalibrationOptions());
  ASSERT_FALSE(result.ok());
  EXPECT_NE(result.message().find("joint2.theta"), std::string::npos) << result.message();
}

TEST(Calibration, UnknownParameterNameIsAnError) {
  testing::SceneOptions options;
  options.poses_per_station = 3;
  const testing::SyntheticScene scene = testing::MakeSyntheticScene(options);
  CalibrationProblemInput input = testing::InputFor(scene, scene.truth);
  input.estimated.push_back("camera.focus");
  const StatusOr<CalibrationResult> result = Calibrate(input, CalibrationOptions());
  ASSERT_FALSE(result.ok());
  EXPECT_NE(result.message().find("camera.focus"), std::string::npos) << result.message();
}

// With noise sigma the variance factor estimates sigma (eq. 26) and the
// reported standard deviations describe the actual errors. Averaged over
// seeds 20..27 (printed) to keep the test fast; the 50-seed figure belongs in
// `robocal bench`.
TEST(Calibration, TrustRegionRadiiAreValidated) {
  CalibrationOptions options;
  std::string error;
  EXPECT_TRUE(options.IsValid(&error)) << error;
  options.initial_trust_region_radius = 1e9;  // above the default cap 1e8
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("trust region"), std::string::npos) << error;
  options.initial_trust_region_radius = 0.0;
  EXPECT_FALSE(options.IsValid(&error));
}

TEST(Calibration, NoisyDataSigma0AndReportedStd) {
  const double noise_px = 0.5;
  double sum_sigma0 = 0.0, sum_square_z = 0.0;
  int count_z = 0, runs = 0;
  for (std::uint64_t seed = 20; seed < 28; ++seed) {
    testing::SceneOptions options;
    options.seed = seed;
    options.num_stations = 1;
    options.poses_per_station = 15;
    options.noise_px = noise_px;
    const testing::SyntheticScene scene = testing::MakeSyntheticScene(options);
    const SystemState start = testing::PerturbedStart(scene, 0.005, 0.02, seed);
    const StatusOr<CalibrationResult> result =
        Calibrate(testing::InputFor(scene, start), CalibrationOptions());
    ASSERT_TRUE(result.ok()) << "seed " << seed << ": " << result.message();
    sum_sigma0 += result->sigma0;
    ++runs;
    for (const ParameterEstimate& p : result->parameters) {
      if (!p.estimated) continue;
      const double z = (p.value - GetNamedValue(p.name, scene.truth).value()) / p.std;
      sum_square_z += z * z;
      ++count_z;
    }
    // Gruen's test on a parameter that is exactly zero in truth is rarely
    // significant; here just check the fields are consistent.
    for (const ParameterEstimate& p : result->parameters) {
      if (!p.estimated) continue;
      EXPECT_NEAR(p.T, p.value * p.value / (p.std * p.std), 1e-9 * p.T + 1e-12);
      EXPECT_EQ(p.significant, p.T > result->F_threshold_alpha_01);
    }
  }
  const double mean_sigma0 = sum_sigma0 / runs;
  const double rms_z = std::sqrt(sum_square_z / count_z);
  std::printf("noise %.2f px over %d seeds (20..27): mean sigma0 %.4f px, RMS(error/std) %.3f\n",
              noise_px, runs, mean_sigma0, rms_z);
  EXPECT_NEAR(mean_sigma0 / noise_px, 1.0, 0.05);
  EXPECT_GT(rms_z, 0.75);
  EXPECT_LT(rms_z, 1.3);
}

// P_ll = diag(1 / sigma_k^2) with sigma_k = 0.3 px in even and 0.9 px in odd
// captures: the weighted variance factor is then ~1 (unit weight), and the
// unweighted RMS of the residuals reflects the mixture.
TEST(Calibration, PointWeightsEnterTheVarianceFactor) {
  testing::SceneOptions options;
  options.seed = 51;
  options.num_stations = 1;
  options.poses_per_station = 15;
  testing::SyntheticScene scene = testing::MakeSyntheticScene(options);
  std::mt19937_64 rng(52);
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (size_t j = 0; j < scene.captures.size(); ++j) {
    const double sigma = j % 2 == 0 ? 0.3 : 0.9;
    for (ImagePoint& point : scene.captures[j].points) {
      point.p_i += sigma * Eigen::Vector2d(gauss(rng), gauss(rng));
      scene.captures[j].weights.push_back(1.0 / (sigma * sigma));
    }
  }
  const StatusOr<CalibrationResult> result = Calibrate(
      testing::InputFor(scene, testing::PerturbedStart(scene, 0.005, 0.02, 53)), CalibrationOptions());
  ASSERT_TRUE(result.ok()) << result.message();
  std::printf("weighted: sigma0 %.4f (expected 1), rms %.3f px\n", result->sigma0, result->rms_px);
  EXPECT_NEAR(result->sigma0, 1.0, 0.05);
  // Unweighted: sqrt(2 * mean(sigma^2)) = sqrt(2 * 0.45) = 0.95 px.
  EXPECT_NEAR(result->rms_px, std::sqrt(2.0 * 0.45), 0.1);
}

}  // namespace
}  // namespace robocal
