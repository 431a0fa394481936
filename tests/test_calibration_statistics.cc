// Statistical acceptance of the calibration on the paper's camera cell
// (issue 3 "Acceptance"; docs/simulation.md "Acceptance tests"). Seeds are
// fixed and printed.
#include <cmath>
#include <cstdio>
#include <map>

#include <gtest/gtest.h>

#include "robocal/evaluation.h"
#include "robocal/nominal_model.h"
#include "simulation_test_util.h"

namespace robocal {
namespace {

using testing::SimulateAndCalibrate;
using testing::SimulatedCalibration;

// Parameter groups of the acceptance criterion. Groups of one unit compare
// RMS(error) with RMS(sigma) directly; the camera parameters (mixed units)
// are each divided by their mean reported sigma first.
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
  return "camera (normalised)";
}

TEST(CalibrationStatistics, ReportedSigmaMatchesActualErrorsOver50Seeds) {
  constexpr int kSeeds = 50;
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
  struct Sums { double error2 = 0, sigma2 = 0; int count = 0; };
  std::map<std::string, Sums> groups;
  for (const auto& [name, values] : errors) {
    const std::string group = GroupOf(name);
    double scale = 1.0;
    if (group == "camera (normalised)") {
      double mean_sigma = 0.0;
      for (double sigma : sigmas[name]) mean_sigma += sigma / values.size();
      scale = 1.0 / mean_sigma;
    }
    for (size_t k = 0; k < values.size(); ++k) {
      groups[group].error2 += std::pow(values[k] * scale, 2);
      groups[group].sigma2 += std::pow(sigmas[name][k] * scale, 2);
      ++groups[group].count;
    }
  }
  ASSERT_GE(groups.size(), 5u);
  for (const auto& [group, sums] : groups) {
    const double ratio = std::sqrt(sums.error2 / sums.sigma2);
    std::printf("[ group    ] %-24s RMS(error)/RMS(sigma) = %.3f  (%d samples)\n", group.c_str(),
                ratio, sums.count);
    EXPECT_GE(ratio, 0.8) << group;
    EXPECT_LE(ratio, 1.25) << group;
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

TEST(CalibrationStatistics, CalibratedEvaluationErrorIsFarBelowNominal) {
  SimulationOptions options;
  options.seed = 31;
  options.noise_px = 1.0;
  std::printf("[ seed     ] %llu\n", static_cast<unsigned long long>(options.seed));
  const std::unique_ptr<SimulatedCalibration> run = SimulateAndCalibrate(options);
  ASSERT_TRUE(run->result.ok()) << run->result.message();
  const std::vector<ControlPoint>& points = run->scenario.control_points;
  const CalibrationResult nominal_fit =
      CalibrateNominalModel(run->simulation.dataset, *run->sensor, points, run->result->state)
          .value();
  EvaluationOptions evaluation = NoiseFreeEvaluation(run->scenario);
  evaluation.noise_px = 1.0;
  const SystemState& truth = run->simulation.truth;
  const std::vector<Rigid3d> poses =
      DrawEvaluationPoses(truth, *run->sensor, points, evaluation).value();
  const ModelEvaluation nominal =
      EvaluateModel("nominal", truth, nominal_fit.state, *run->sensor, points, poses, evaluation)
          .value();
  const ModelEvaluation calibrated = EvaluateModel("calibrated", truth, run->result->state,
                                                   *run->sensor, points, poses, evaluation)
                                         .value();
  std::printf("[ result   ] mean E_RMS nominal %.3f px, calibrated %.3f px (%.1f %% lower)\n",
              nominal.mean_E_RMS_px, calibrated.mean_E_RMS_px,
              100.0 * (1.0 - calibrated.mean_E_RMS_px / nominal.mean_E_RMS_px));
  EXPECT_EQ(nominal.poses.size(), poses.size());
  EXPECT_EQ(calibrated.poses.size(), poses.size());
  EXPECT_LE(calibrated.mean_E_RMS_px, 0.15 * nominal.mean_E_RMS_px);
}

}  // namespace
}  // namespace robocal
