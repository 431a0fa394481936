#include "discovery_baseline.h"

#include <utility>

#include <gtest/gtest.h>

namespace robocal::testing {

DiscoveryBaseline FitDiscoveryBaseline(std::uint64_t seed, const InjectedEffects& effects,
                                       double noise_px, int poses_per_station,
                                       double seconds_per_capture) {
  SceneOptions options;
  options.seed = seed;
  options.poses_per_station = poses_per_station;
  options.noise_px = noise_px;
  DiscoveryBaseline baseline{MakeSyntheticScene(options), {}, {}};
  if (seconds_per_capture > 0.0) {
    for (size_t j = 0; j < baseline.scene.captures.size(); ++j) {
      baseline.scene.captures[j].time_s = seconds_per_capture * static_cast<double>(j);
    }
  }
  EXPECT_TRUE(InjectEffects(effects, baseline.scene.truth, baseline.scene.camera,
                            baseline.scene.control_points, kDiscoveryImageCentre,
                            &baseline.scene.captures)
                  .ok());
  baseline.input = InputFor(baseline.scene, baseline.scene.truth);
  StatusOr<CalibrationResult> result = Calibrate(baseline.input, {});
  EXPECT_TRUE(result.ok()) << result.message();
  if (result.ok()) baseline.result = std::move(result).value();
  baseline.input.start = baseline.result.state;
  return baseline;
}

StatusOr<DiscoveryReport> DiscoverEveryFourthHeldOut(const CalibrationProblemInput& input,
                                                     const DiscoveryProgress& progress) {
  CalibrationProblemInput fit = input;
  std::vector<CaptureObservations> holdout;
  fit.captures.clear();
  for (size_t j = 0; j < input.captures.size(); ++j) {
    (j % 4 == 3 ? holdout : fit.captures).push_back(input.captures[j]);
  }
  DiscoveryOptions options;
  options.propose_fixing = false;
  return DiscoverModelGaps(fit, holdout, kDiscoveryImageCentre, options, progress);
}

}  // namespace robocal::testing
