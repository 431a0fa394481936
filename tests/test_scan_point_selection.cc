// The point selection of the Gauss-Helmert adjustment
// (scan_point_selection.h): the robust scale and the two rules on their own,
// and sigma0 / the reported sigmas of CalibrateScans over 20 seeds on
// points as the matcher delivers them: Gaussian noise plus 1 % gross errors
// (uniform within the 10 mm band), the paper's 2 x median filter at the
// true pose as the first selection.
#include "robocal/scan_point_selection.h"

#include <algorithm>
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

std::vector<double> NormalSample(int count, double sigma, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, sigma);
  std::vector<double> values(static_cast<size_t>(count));
  for (double& value : values) value = gauss(rng);
  return values;
}

TEST(ScanPointSelection, RobustScaleOfANormalSampleIsItsSigma) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const double scale = RobustScale(NormalSample(20000, 0.5e-3, seed));
    EXPECT_NEAR(scale / 0.5e-3, 1.0, 0.03) << "seed " << seed;
  }
  EXPECT_EQ(RobustScale({}), 0.0);
  EXPECT_DOUBLE_EQ(RobustScale({-1.0, 2.0, 3.0}), 1.482602218505602 * 2.0);
}

TEST(ScanPointSelection, PaperRuleKeepsAboutEightyTwoPercent) {
  const std::vector<double> d = NormalSample(20000, 1.0, 7);
  const std::vector<bool> keep = WithinMedianFactor(d, 2.0);
  double kept = 0.0, square = 0.0;
  for (size_t k = 0; k < d.size(); ++k) {
    if (!keep[k]) continue;
    kept += 1.0;
    square += d[k] * d[k];
  }
  // |d| < 2 * 0.6745 sigma: 2 Phi(1.349) - 1 = 0.823; spread 0.69 sigma.
  EXPECT_NEAR(kept / static_cast<double>(d.size()), 0.823, 0.01);
  EXPECT_NEAR(std::sqrt(square / kept), 0.69, 0.02);
}

TEST(ScanPointSelection, GaussianRuleKeepsThreeSigmaAndDropsGrossErrors) {
  std::vector<double> d = NormalSample(20000, 1.0, 8);
  for (size_t k = 0; k < 200; ++k) d[k] = 10.0 + static_cast<double>(k);  // 1 % gross errors
  ScanPointSelection selection;
  double scale = 0.0;
  const std::vector<bool> keep = WithinSigmaFactor(d, selection, &scale);
  EXPECT_NEAR(scale, 1.0, 0.04);  // the MAD hardly moves with 1 % outliers
  int gross_kept = 0, kept = 0;
  for (size_t k = 0; k < d.size(); ++k) {
    kept += keep[k] ? 1 : 0;
    gross_kept += k < 200 && keep[k] ? 1 : 0;
  }
  EXPECT_EQ(gross_kept, 0);
  EXPECT_NEAR(kept / 19800.0, 0.9973, 0.002);
  // Noise-free: the floor keeps every point near the surface.
  const std::vector<bool> exact = WithinSigmaFactor({1e-17, -2e-17, 0.0, 1e-16}, selection, &scale);
  EXPECT_EQ(scale, selection.min_scale_m);
  for (bool k : exact) EXPECT_TRUE(k);
}

// Points of two faces (z = 0 and the plane x = 0.05 m), dense on a lateral
// grid, with Gaussian noise along each face's normal: the kept points are
// about `count`, spread over both faces, and their distances from the faces
// have the noise's spread (a 3D grid over the noisy points would keep one
// point per occupied cell, over-representing the tails).
TEST(ScanPointSelection, SpreadOverFacesKeepsTheNoiseDistribution) {
  constexpr double kSigma = 0.5e-3;
  double square = 0.0;
  long kept_total = 0;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> gauss(0.0, kSigma);
    std::uniform_real_distribution<double> lateral(0.0, 0.05);
    std::vector<Eigen::Vector3d> on_face;
    std::vector<double> distance;
    std::vector<int> faces;
    for (int k = 0; k < 20000; ++k) {
      const int face = k % 5 == 0 ? 1 : (k % 7 == 0 ? -1 : 0);
      const Eigen::Vector3d q = face == 1 ? Eigen::Vector3d(0.05, lateral(rng), lateral(rng))
                                          : Eigen::Vector3d(lateral(rng), lateral(rng), 0.0);
      on_face.push_back(q);
      distance.push_back(gauss(rng));
      faces.push_back(face);
    }
    const std::vector<int> kept = SpreadOverFaces(on_face, faces, 500, seed);
    EXPECT_NEAR(static_cast<double>(kept.size()), 500.0, 25.0) << "seed " << seed;
    EXPECT_TRUE(std::is_sorted(kept.begin(), kept.end()));
    int on_second = 0;
    for (const int k : kept) {
      ASSERT_GE(faces[static_cast<size_t>(k)], 0);
      on_second += faces[static_cast<size_t>(k)] == 1 ? 1 : 0;
      square += distance[static_cast<size_t>(k)] * distance[static_cast<size_t>(k)];
      ++kept_total;
    }
    EXPECT_GT(on_second, 50) << "seed " << seed << ": both faces are sampled";
  }
  // 10 000 kept distances: the spread to about 1 % (1 / sqrt(2 n)).
  EXPECT_NEAR(std::sqrt(square / static_cast<double>(kept_total)) / kSigma, 1.0, 0.03);
  // Not more than `count` points: all of them.
  const std::vector<int> all = SpreadOverFaces({Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones()},
                                               {0, -1}, 500, 1);
  EXPECT_EQ(all, std::vector<int>({0}));
}

TEST(ScanPointSelection, OptionsAndNames) {
  ScanPointSelection selection;
  std::string error;
  EXPECT_TRUE(selection.IsValid(&error));
  selection.sigma_factor = 0.0;
  EXPECT_FALSE(selection.IsValid(&error));
  EXPECT_NE(error.find("sigma_factor"), std::string::npos);
  ScanPointRule rule = ScanPointRule::kKeep;
  EXPECT_TRUE(ParseScanPointRule("gaussian", &rule));
  EXPECT_EQ(rule, ScanPointRule::kGaussian);
  EXPECT_TRUE(ParseScanPointRule("paper", &rule));
  EXPECT_EQ(rule, ScanPointRule::kKeep);
  EXPECT_FALSE(ParseScanPointRule("median", &rule));
  EXPECT_STREQ(ScanPointRuleName(ScanPointRule::kGaussian), "gaussian");
}

// Per seed: noise from the sensor's covariance, 1 % of the points moved
// along their face normal by up to +-10 mm, first selection by the paper's
// rule at the true pose; sigma0 / sigma_ref and the parameter errors.
struct SeedFigures {
  double lowest = 1e9, highest = 0.0;
  testing::ParameterErrorSums sums;
};

SeedFigures RunSeeds(ScanPointRule rule, int seeds) {
  constexpr double kSigma = 0.5e-3;
  testing::ScanSceneOptions options;
  options.seed = 41;
  options.points_per_scan = 300;
  const testing::ScanScene scene = testing::MakeScanScene(options);
  const PointSensor& sensor = testing::StructuredLightSensor(kSigma, false);
  SeedFigures figures;
  for (int seed = 0; seed < seeds; ++seed) {
    std::mt19937_64 rng(3000 + seed);
    std::normal_distribution<double> gauss(0.0, 1.0);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    ScanCalibrationInput input = testing::ScanInputFor(
        scene, testing::PerturbedScanStart(scene, 0.002, 0.005, 4000 + seed), true);
    input.sensor = &sensor;
    for (ScanObservations& scan : input.scans) {
      std::vector<double> distances;
      for (size_t k = 0; k < scan.points_s.size(); ++k) {
        Eigen::Vector3d& m = scan.points_s[k];
        const Eigen::Vector3d normal_s =
            scan.T_s_w->rotation * scene.target->Faces()[static_cast<size_t>(scan.faces[k])].normal_w;
        const Eigen::Matrix3d L = sensor.PointCovariance(m).llt().matrixL();
        m += L * Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng));
        if (unit(rng) < 0.01) m += (2.0 * unit(rng) - 1.0) * 0.010 * normal_s;
        const Rigid3d& T_s_w = *scan.T_s_w;
        const SurfaceFace& face = scene.target->Faces()[static_cast<size_t>(scan.faces[k])];
        distances.push_back(normal_s.dot(m) - face.offset_m - normal_s.dot(T_s_w.translation));
      }
      scan.selected = WithinMedianFactor(distances, 2.0);
    }
    ScanCalibrationOptions calibration;
    calibration.selection.rule = rule;
    const StatusOr<CalibrationResult> result = CalibrateScans(input, calibration);
    if (!result.ok()) {
      ADD_FAILURE() << "seed " << seed << ": " << result.message();
      continue;
    }
    const double ratio = result->sigma0 / kSigma;
    figures.lowest = std::min(figures.lowest, ratio);
    figures.highest = std::max(figures.highest, ratio);
    figures.sums.Add(*result, scene.truth);
  }
  return figures;
}

TEST(ScanPointSelection, GaussianRuleGivesUnbiasedSigma0InEverySeed) {
  // 20 seeds; 3 in the sanitized tree (support/build_flavour.h).
  constexpr int kSeeds = testing::SeedsForThisBuild(20, 3);
  const SeedFigures gaussian = RunSeeds(ScanPointRule::kGaussian, kSeeds);
  std::printf("gaussian selection: sigma0 / sigma over %d seeds %.4f .. %.4f\n", kSeeds,
              gaussian.lowest, gaussian.highest);
  EXPECT_GT(gaussian.lowest, 0.95);
  EXPECT_LT(gaussian.highest, 1.05);
  // 20 seeds: the ratio of one parameter scatters by ~1 / sqrt(40) = 16 %;
  // its mean over the parameters is much tighter.
  double mean_ratio = 0.0;
  for (const auto& entry : gaussian.sums.error_square) mean_ratio += gaussian.sums.Ratio(entry.first);
  mean_ratio /= static_cast<double>(gaussian.sums.error_square.size());
  std::printf("gaussian selection: mean RMS error / RMS sigma over %zu parameters %.3f\n",
              gaussian.sums.error_square.size(), mean_ratio);
  if (testing::ChecksStatisticsOverSeeds()) {
    EXPECT_GT(mean_ratio, 0.85);
    EXPECT_LT(mean_ratio, 1.18);
  }

  // The paper's filter alone measures the filter: sigma0 ~ 0.69 sigma.
  const SeedFigures paper = RunSeeds(ScanPointRule::kKeep, 3);
  std::printf("paper selection: sigma0 / sigma over 3 seeds %.4f .. %.4f\n", paper.lowest,
              paper.highest);
  EXPECT_LT(paper.highest, 0.8);
}

}  // namespace
}  // namespace robocal
