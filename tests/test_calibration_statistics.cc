// Statistical acceptance of the calibration on the paper's camera cell
// (issue 3 "Acceptance"; docs/simulation.md "Acceptance tests"). Seeds are
// fixed and printed.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>

#include <gtest/gtest.h>

#include "robocal/evaluation.h"
#include "robocal/nominal_model.h"
#include "simulation_test_util.h"
#include "support/build_flavour.h"

namespace robocal {
namespace {

using testing::SimulateAndCalibrate;
using testing::SimulatedCalibration;

// Parameter groups of the acceptance criterion: RMS(actual errors) /
// RMS(reported sigma) per group. Within a group every parameter is first
// divided by its mean reported sigma over the seeds, so that each parameter
// weighs equally (in raw units one parameter with a large sigma, e.g.
// hand_eye.tz, would decide the group alone; the raw ratio is printed too).
// The camera parameters (mixed units) form one group.
std::string GroupOf(const std::string& name) {
  const auto ends_with = [&](const char* suffix) {
    const std::string s(suffix);
    return name.size() >= s.size() && name.compare(name.size() - s.size(), s.size(), s) == 0;
  };
  if (name.rfind("joint", 0) == 0) {
    return (ends_with(".d") || ends_with(".a")) ? "joint lengths" : "joint angles";
  }
  const bool translation = ends_with(".tx") || ends_with(".ty") || ends_with(".tz");
  if (name.rfind("hand_eye", 0) == 0) {
    return translation ? "hand-eye translation" : "hand-eye rotation";
  }
  if (name.rfind("world_base", 0) == 0) {
    return translation ? "world-base translation" : "world-base rotation";
  }
  return "camera";
}

TEST(CalibrationStatistics, ReportedSigmaMatchesActualErrorsOver50Seeds) {
  // 50 seeds; 3 in the sanitized tree (support/build_flavour.h).
  constexpr int kSeeds = testing::SeedsForThisBuild(50, 3);
  constexpr double kNoisePx = 1.0;
  std::map<std::string, std::vector<double>> errors, sigmas;  // by parameter name
  std::printf("[ seeds    ] 1 px noise, fixed at truth, seeds 1..%d\n", kSeeds);
  for (int seed = 1; seed <= kSeeds; ++seed) {
    SimulationOptions options;
    options.seed = static_cast<std::uint64_t>(seed);
    options.noise_px = kNoisePx;
    const std::unique_ptr<SimulatedCalibration> run = SimulateAndCalibrate(options);
    ASSERT_TRUE(run->result.ok()) << "seed " << seed << ": " << run->result.message();
    const CalibrationResult& result = *run->result;
    // sigma0 (eq. 26) estimates the injected noise.
    EXPECT_NEAR(result.sigma0, kNoisePx, 0.05 * kNoisePx) << "seed " << seed;
    SystemState truth = run->simulation.truth;
    for (const ParameterEstimate& estimate : result.parameters) {
      if (!estimate.estimated) continue;
      const double true_value = *FindNamedValue(estimate.name, &truth);
      double error = estimate.value - true_value;
      if (estimate.unit == "rad" && estimate.name.rfind("joint", 0) != 0) error = WrapAngle(error);
      errors[estimate.name].push_back(error);
      sigmas[estimate.name].push_back(estimate.std);
    }
  }
  struct Sums { double error2 = 0, sigma2 = 0, raw_error2 = 0, raw_sigma2 = 0; int count = 0; };
  std::map<std::string, Sums> groups;
  for (const auto& [name, values] : errors) {
    const std::string group = GroupOf(name);
    double mean_sigma = 0.0;
    for (double sigma : sigmas[name]) mean_sigma += sigma / values.size();
    ASSERT_GT(mean_sigma, 0.0) << name;
    for (size_t k = 0; k < values.size(); ++k) {
      Sums& sums = groups[group];
      sums.error2 += std::pow(values[k] / mean_sigma, 2);
      sums.sigma2 += std::pow(sigmas[name][k] / mean_sigma, 2);
      sums.raw_error2 += std::pow(values[k], 2);
      sums.raw_sigma2 += std::pow(sigmas[name][k], 2);
      ++sums.count;
    }
  }
  for (const auto& [name, values] : errors) {
    double z2 = 0.0, worst = 0.0;
    int worst_seed = 0;
    for (size_t k = 0; k < values.size(); ++k) {
      const double z = values[k] / sigmas[name][k];
      z2 += z * z;
      if (std::abs(z) > std::abs(worst)) { worst = z; worst_seed = static_cast<int>(k) + 1; }
    }
    if (std::getenv("ROBOCAL_PRINT_PARAMETERS")) std::printf("[ param    ] %-22s RMS(error/sigma) = %.3f, largest %.2f (seed %d)\n", name.c_str(),
                std::sqrt(z2 / values.size()), worst, worst_seed);
  }
  ASSERT_GE(groups.size(), 5u);
  for (const auto& [group, sums] : groups) {
    const double ratio = std::sqrt(sums.error2 / sums.sigma2);
    const double raw_ratio = std::sqrt(sums.raw_error2 / sums.raw_sigma2);
    std::printf("[ group    ] %-24s RMS(error)/RMS(sigma) = %.3f (raw units %.3f, %d samples)\n",
                group.c_str(), ratio, raw_ratio, sums.count);
    if (testing::ChecksStatisticsOverSeeds()) {
      EXPECT_GE(ratio, 0.8) << group;
      EXPECT_LE(ratio, 1.25) << group;
    }
  }
}

EvaluationOptions NoiseFreeEvaluation(const Scenario& scenario) {
  EvaluationOptions options;
  options.poses = scenario.evaluation_poses;
  options.distance = scenario.evaluation_distance;
  options.seed = 99;
  options.noise_px = 0.0;
  options.sampling = scenario.poses;
  return options;
}

TEST(CalibrationStatistics, NoiseFreeWithFixedAtTruthRecoversTheTruth) {
  SimulationOptions options;
  options.seed = 21;
  options.noise_px = 0.0;
  options.fixed_at = FixedAt::kTruth;
  std::printf("[ seed     ] %llu\n", static_cast<unsigned long long>(options.seed));
  const std::unique_ptr<SimulatedCalibration> run = SimulateAndCalibrate(options);
  ASSERT_TRUE(run->result.ok()) << run->result.message();
  SystemState truth = run->simulation.truth;
  double worst = 0.0;
  for (const ParameterEstimate& estimate : run->result->parameters) {
    if (!estimate.estimated) continue;
    const double error = std::abs(estimate.value - *FindNamedValue(estimate.name, &truth));
    EXPECT_LT(error, 1e-9) << estimate.name;
    worst = std::max(worst, error);
  }
  std::printf("[ result   ] largest |estimate - truth| = %.3g (SI)\n", worst);
  const EvaluationOptions evaluation = NoiseFreeEvaluation(run->scenario);
  const std::vector<Rigid3d> poses =
      DrawEvaluationPoses(truth, *run->sensor, run->scenario.control_points, evaluation).value();
  const ModelEvaluation calibrated =
      EvaluateModel("calibrated", truth, run->result->state, *run->sensor,
                    run->scenario.control_points, poses, evaluation)
          .value();
  std::printf("[ result   ] E_RMS = %.3g px, E_T = %.3g m, E_R = %.3g rad\n",
              calibrated.mean_E_RMS_px, calibrated.mean_E_T_m, calibrated.mean_E_R_rad);
  EXPECT_EQ(calibrated.poses.size(), poses.size());
  for (const PoseEvaluation& pose : calibrated.poses) EXPECT_LT(pose.E_RMS_px, 1e-6);
}

TEST(CalibrationStatistics, NoiseFreeWithFixedAtNominalStillEvaluatesToZero) {
  SimulationOptions options;
  options.seed = 22;
  options.noise_px = 0.0;
  options.fixed_at = FixedAt::kNominal;
  std::printf("[ seed     ] %llu\n", static_cast<unsigned long long>(options.seed));
  const std::unique_ptr<SimulatedCalibration> run = SimulateAndCalibrate(options);
  ASSERT_TRUE(run->result.ok()) << run->result.message();
  EXPECT_LT(run->result->rms_px, 1e-6);
  const SystemState& truth = run->simulation.truth;
  const EvaluationOptions evaluation = NoiseFreeEvaluation(run->scenario);
  const std::vector<Rigid3d> poses =
      DrawEvaluationPoses(truth, *run->sensor, run->scenario.control_points, evaluation).value();
  const ModelEvaluation calibrated =
      EvaluateModel("calibrated", truth, run->result->state, *run->sensor,
                    run->scenario.control_points, poses, evaluation)
          .value();
  std::printf("[ result   ] E_RMS = %.3g px, E_T = %.3g m, E_R = %.3g rad\n",
              calibrated.mean_E_RMS_px, calibrated.mean_E_T_m, calibrated.mean_E_R_rad);
  EXPECT_EQ(calibrated.poses.size(), poses.size());
  for (const PoseEvaluation& pose : calibrated.poses) EXPECT_LT(pose.E_RMS_px, 1e-6);
  // The fixed offsets are wrong, so the hand-eye pose must have absorbed them.
  EXPECT_GT((run->result->state.hand_eye - truth.hand_eye).norm(), 1e-6);
}

// Mean over seeds 1..10 of the per-run mean E_RMS (10 evaluation poses each).
// Single runs vary with the drawn joint errors and evaluation poses (single
// seeds were seen between 84 % and 97 %; docs/evaluation.md "Measured").
// The evaluation images are noise-free (docs/evaluation.md "Noise"): the
// metric then measures the models, not the noise of the evaluation images.
// The same comparison with 1 px noise on them is printed for reference.
TEST(CalibrationStatistics, CalibratedEvaluationErrorIsFarBelowNominal) {
  double sum_nominal[2] = {0, 0}, sum_calibrated[2] = {0, 0};
  constexpr int kSeeds = testing::SeedsForThisBuild(10, 2);
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    SimulationOptions options;
    options.seed = seed;
    options.noise_px = 1.0;
    const std::unique_ptr<SimulatedCalibration> run = SimulateAndCalibrate(options);
    ASSERT_TRUE(run->result.ok()) << "seed " << seed << ": " << run->result.message();
    const std::vector<ControlPoint>& points = run->scenario.control_points;
    const CalibrationResult nominal_fit =
        CalibrateNominalModel(run->simulation.dataset, *run->sensor, points, run->result->state)
            .value();
    const SystemState& truth = run->simulation.truth;
    for (int noisy = 0; noisy < 2; ++noisy) {
      EvaluationOptions evaluation = NoiseFreeEvaluation(run->scenario);
      evaluation.noise_px = noisy ? 1.0 : 0.0;
      const std::vector<Rigid3d> poses =
          DrawEvaluationPoses(truth, *run->sensor, points, evaluation).value();
      const ModelEvaluation nominal = EvaluateModel("nominal", truth, nominal_fit.state,
                                                    *run->sensor, points, poses, evaluation)
                                          .value();
      const ModelEvaluation calibrated = EvaluateModel("calibrated", truth, run->result->state,
                                                       *run->sensor, points, poses, evaluation)
                                             .value();
      std::printf("[ seed %2llu  ] evaluation noise %d px: E_RMS nominal %.3f px, calibrated %.3f px;"
                  " E_T %.3f -> %.3f mm; E_R %.4f -> %.4f deg\n",
                  static_cast<unsigned long long>(seed), noisy, nominal.mean_E_RMS_px,
                  calibrated.mean_E_RMS_px, nominal.mean_E_T_m * 1e3, calibrated.mean_E_T_m * 1e3,
                  nominal.mean_E_R_rad * 180 / M_PI, calibrated.mean_E_R_rad * 180 / M_PI);
      EXPECT_EQ(nominal.poses.size(), poses.size());
      EXPECT_EQ(calibrated.poses.size(), poses.size());
      sum_nominal[noisy] += nominal.mean_E_RMS_px;
      sum_calibrated[noisy] += calibrated.mean_E_RMS_px;
    }
  }
  for (int noisy = 0; noisy < 2; ++noisy) {
    std::printf("[ result   ] evaluation noise %d px: mean E_RMS nominal %.3f px, calibrated %.3f px"
                " (%.1f %% lower)\n",
                noisy, sum_nominal[noisy] / kSeeds, sum_calibrated[noisy] / kSeeds,
                100.0 * (1.0 - sum_calibrated[noisy] / sum_nominal[noisy]));
  }
  // Single seeds go down to 84 %: the 85 % holds for the mean over 10.
  if (testing::ChecksStatisticsOverSeeds()) {
    EXPECT_LE(sum_calibrated[0], 0.15 * sum_nominal[0]);
  }
}

}  // namespace
}  // namespace robocal
