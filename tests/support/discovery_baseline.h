// The baseline fit of a synthetic scene with injected discovery effects: the
// fixture of tests/test_discovery.cc and tests/test_discovery_effects.cc.
#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "robocal/calibration.h"
#include "robocal/discovery.h"
#include "robocal/effect_injection.h"
#include "synthetic_scene.h"

namespace robocal::testing {

// The image centre the discovery tests use for pixel effects (the synthetic
// camera's 1280 x 1024 image).
inline const Eigen::Vector2d kDiscoveryImageCentre(640.0, 512.0);

// A scene with injected effects, its fit input (start = the baseline's
// solution) and the baseline fit (Calibrate with default options).
struct DiscoveryBaseline {
  SyntheticScene scene;
  CalibrationProblemInput input;
  CalibrationResult result;
};

// MakeSyntheticScene with this seed, poses per station and noise, capture j
// taken at time_s = j * seconds_per_capture when that is > 0 (else no time),
// then InjectEffects (pixel effects about kDiscoveryImageCentre, time
// effects at those times), then the fit. Failures are reported as gtest
// failures (EXPECT), not thrown.
DiscoveryBaseline FitDiscoveryBaseline(std::uint64_t seed, const InjectedEffects& effects,
                                       double noise_px, int poses_per_station = 20,
                                       double seconds_per_capture = 0.0);

// The discovery loop with every fourth capture of `input` held out (input.start
// the baseline solution), default options without the fixing proposals.
StatusOr<DiscoveryReport> DiscoverEveryFourthHeldOut(const CalibrationProblemInput& input,
                                                     const DiscoveryProgress& progress = {});

}  // namespace robocal::testing
