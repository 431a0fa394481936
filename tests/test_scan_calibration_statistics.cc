// The statistical claims of the Gauss-Helmert adjustment (paper eqs. 37, 40)
// over 100 seeds: one pose set of the paper's 3D cell (15 scans x 300
// points), new sensor noise per seed (drawn from the sensor's own
// PointCovariance), adjusted from a perturbed start. Per estimated
// parameter, RMS(actual error) / RMS(reported sigma) must lie in 0.8-1.25
// (with 100 seeds the ratio scatters by about 1/sqrt(200) = 7 %, so the
// band is ~3 standard deviations wide), and in every seed sigma0 must be
// within 5 % of the injected noise sigma_ref (r ~ 4500: sigma0 scatters by
// ~1 %). Two regimes: isotropic 0.5 mm, and along the viewing ray
// (sigma_ray = 4 mm (z / 1 m)^2, ~0.5 mm at the working distance, lateral
// 0.3 of it) with the full per-point Q_ll.
#include <cmath>
#include <cstdio>
#include <random>

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

#include "robocal/scan_calibration.h"
#include "support/build_flavour.h"
#include "support/parameter_errors.h"
#include "support/synthetic_scan_scene.h"

namespace robocal {
namespace {

// 100 seeds; 5 in the sanitized tree (support/build_flavour.h).
constexpr int kSeeds = testing::SeedsForThisBuild(100, 5);

void RunSeeds(double sigma_m, bool along_ray) {
  testing::ScanSceneOptions options;
  options.seed = 40;
  options.points_per_scan = 300;
  options.noise_m = sigma_m;
  options.along_ray = along_ray;
  // The noise-free design; noise is added per seed below.
  testing::ScanScene scene = testing::MakeScanScene([&] {
    testing::ScanSceneOptions design = options;
    design.noise_m = 0.0;
    return design;
  }());
  scene.sensor = &testing::StructuredLightSensor(sigma_m, along_ray);
  testing::ParameterErrorSums sums;
  int failures = 0;
  double worst_sigma0 = 0.0;
  for (int seed = 0; seed < kSeeds; ++seed) {
    std::mt19937_64 rng(1000 + seed);
    std::normal_distribution<double> gauss(0.0, 1.0);
    ScanCalibrationInput input = testing::ScanInputFor(
        scene, testing::PerturbedScanStart(scene, 0.002, 0.005, 2000 + seed), true);
    for (ScanObservations& scan : input.scans) {
      for (Eigen::Vector3d& m : scan.points_s) {
        const Eigen::Matrix3d L = scene.sensor->PointCovariance(m).llt().matrixL();
        m += L * Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng));
      }
    }
    ScanCalibrationOptions calibration;
    calibration.adjustment.num_threads = 2;
    const StatusOr<CalibrationResult> result = CalibrateScans(input, calibration);
    if (!result.ok()) {
      ADD_FAILURE() << "seed " << seed << ": " << result.message();
      if (++failures > 3) return;
      continue;
    }
    const double sigma_ref = std::sqrt(ReferenceVariance(input, true));
    const double deviation = std::abs(result->sigma0 / sigma_ref - 1.0);
    worst_sigma0 = std::max(worst_sigma0, deviation);
    EXPECT_LT(deviation, 0.05) << "seed " << seed << ": sigma0 " << result->sigma0 << " m, injected "
                               << sigma_ref << " m";
    sums.Add(*result, scene.truth);
  }
  std::printf("%s noise: largest |sigma0 / sigma_ref - 1| over %d seeds: %.3f\n",
              along_ray ? "along-ray" : "isotropic", kSeeds, worst_sigma0);
  double lowest = 1e9, highest = 0.0;
  for (const auto& [name, sum] : sums.error_square) {
    const double ratio = sums.Ratio(name);
    lowest = std::min(lowest, ratio);
    highest = std::max(highest, ratio);
    if (testing::ChecksStatisticsOverSeeds()) {
      EXPECT_GT(ratio, 0.8) << name;
      EXPECT_LT(ratio, 1.25) << name;
    }
  }
  std::printf("RMS error / RMS sigma over %zu parameters: %.3f .. %.3f\n", sums.error_square.size(),
              lowest, highest);
}

TEST(ScanCalibrationStatistics, IsotropicNoiseReportedSigmaMatchesActualError) {
  RunSeeds(0.5e-3, false);
}

TEST(ScanCalibrationStatistics, AlongRayNoiseReportedSigmaMatchesActualError) {
  RunSeeds(4e-3, true);
}

}  // namespace
}  // namespace robocal
