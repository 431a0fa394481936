// The 3D sensor's noise taken from the data (issue 25, item 2;
// scan_noise.h, docs/scan-pipeline.md "Noise from the data").
//
// A structured-light sensor whose real noise is 0.5 mm, with no precision
// declared (the plugin's default 0.1 mm), had every scan refused "a wrong or
// flipped pose, or not the object"; declared right, the same scans calibrate
// to sigma0 0.4955 mm. The pipeline now measures the noise in the scans
// (the median of the matcher's robust scatter), matches again with it when
// it and the stated sigma are more than 1.5 times apart, and says so with
// both values; after the adjustment sigma0 is compared with the stated
// sigma_ref the same way.
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "robocal/plugin_context.h"
#include "robocal/robust_scale.h"
#include "robocal/scan_noise.h"
#include "robocal/scan_pipeline.h"
#include "robocal/share_files.h"
#include "robocal/simulator.h"
#include "support/build_flavour.h"

namespace robocal {
namespace {

bool HasNoteWith(const std::vector<std::string>& notes, const std::string& text) {
  for (const std::string& note : notes) {
    if (note.find(text) != std::string::npos) return true;
  }
  return false;
}

// 20 seeds of 20 000 normal values (sigma 0.5 mm) with 5 % gross errors
// uniform in +-10 mm (20 sigma), as a search band around a surface holds
// them: the plain MAD moves by about 6 % (the median of |x| from 0.674 to
// 0.716 sigma), the windowed one (only the 1.25 % of the errors inside 5 s
// count) by about 1.5 %.
TEST(ScanNoiseFromData, TheWindowedScaleIgnoresFarOutliers) {
  double plain_sum = 0.0, windowed_sum = 0.0;
  constexpr int kSeeds = 20;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    std::mt19937_64 random(static_cast<std::uint64_t>(seed));
    std::normal_distribution<double> noise(0.0, 0.5e-3);
    std::uniform_real_distribution<double> outlier(-0.01, 0.01);
    std::bernoulli_distribution gross(0.05);
    std::vector<double> values;
    for (int k = 0; k < 20000; ++k) values.push_back(gross(random) ? outlier(random) : noise(random));
    const double windowed = WindowedRobustScale(values);
    EXPECT_NEAR(windowed / 0.5e-3, 1.0, 0.03) << "seed " << seed;
    plain_sum += RobustScale(values) / 0.5e-3;
    windowed_sum += windowed / 0.5e-3;
  }
  EXPECT_GT(plain_sum / kSeeds, 1.04);
  EXPECT_LT(std::abs(windowed_sum / kSeeds - 1.0), 0.025);
  EXPECT_EQ(WindowedRobustScale({}), 0.0);
  EXPECT_EQ(WindowedRobustScale({0.0, 0.0, 1.0}), 0.0);  // noise-free with one gross error
}

ScanMatch MatchWithNoise(bool found, double noise_m) {
  ScanMatch match;
  match.found = found;
  match.noise_sigma_m = noise_m;
  return match;
}

TEST(ScanNoiseFromData, TheEstimateAndItsNotes) {
  // At least 3 accepted scans: their median; the refused ones do not count.
  ScanNoiseEstimate noise = EstimateScanNoise(
      {MatchWithNoise(true, 0.5e-3), MatchWithNoise(true, 0.52e-3), MatchWithNoise(true, 0.49e-3),
       MatchWithNoise(false, 5e-3), MatchWithNoise(false, 0.0)},
      0.1e-3);
  EXPECT_DOUBLE_EQ(noise.data_m, 0.5e-3);
  EXPECT_EQ(noise.scans, 3);
  EXPECT_TRUE(noise.Disagrees());
  const std::string note = ScanNoiseNote(noise);
  EXPECT_NE(note.find("0.5 mm"), std::string::npos) << note;
  EXPECT_NE(note.find("0.1 mm"), std::string::npos) << note;
  // Fewer accepted: every measured scan (all refused by too tight gates).
  noise = EstimateScanNoise({MatchWithNoise(false, 0.4e-3), MatchWithNoise(false, 0.6e-3),
                             MatchWithNoise(true, 0.5e-3), MatchWithNoise(false, 0.0)},
                            0.1e-3);
  EXPECT_DOUBLE_EQ(noise.data_m, 0.5e-3);
  EXPECT_EQ(noise.scans, 3);
  // Within the factor 1.5 either way they agree, and no note is made.
  EXPECT_FALSE(EstimateScanNoise({MatchWithNoise(true, 0.14e-3)}, 0.1e-3).Disagrees());
  EXPECT_FALSE(EstimateScanNoise({MatchWithNoise(true, 0.07e-3)}, 0.1e-3).Disagrees());
  EXPECT_TRUE(EstimateScanNoise({MatchWithNoise(true, 0.06e-3)}, 0.1e-3).Disagrees());
  EXPECT_EQ(ScanNoiseNote(EstimateScanNoise({MatchWithNoise(true, 0.14e-3)}, 0.1e-3)), "");
  EXPECT_FALSE(EstimateScanNoise({}, 0.1e-3).Disagrees());  // nothing measured
  EXPECT_FALSE(EstimateScanNoise({MatchWithNoise(true, 0.5e-3)}, 0.0).Disagrees());  // nothing stated
  EXPECT_EQ(Sigma0DisagreementNote(0.55e-3, 0.5e-3), "");
  const std::string sigma0 = Sigma0DisagreementNote(0.496e-3, 0.1e-3);
  EXPECT_NE(sigma0.find("0.496 mm"), std::string::npos) << sigma0;
  EXPECT_NE(sigma0.find("0.1 mm"), std::string::npos) << sigma0;
}

Scenario Paper3dScenario() {
  const StatusOr<std::string> file = FindShareFile("scenarios/paper_3d.json");
  EXPECT_TRUE(file.ok()) << file.message();
  StatusOr<Scenario> scenario = LoadScenario(file.value());
  EXPECT_TRUE(scenario.ok()) << scenario.message();
  return scenario.value();
}

// The dataset without the sensor's precision: the plugin's default stands.
Dataset WithoutPrecision(Dataset dataset) {
  nlohmann::json sensor = nlohmann::json::parse(dataset.sensor.config_json);
  sensor.erase("precision");
  dataset.sensor.config_json = sensor.dump();
  return dataset;
}

// The case on the paper-3d cell (0.5 mm isotropic noise, every 8th
// ray, 15 scans): declared, and with the precision left out. Hidden, every
// scan the declared run uses is used, the matcher's sigma is the noise
// within 5 %, sigma0 is within 5 % of 0.5 mm, every reported sigma within
// 5 % of the declared run's and every estimate within 4 of them of the truth,
// and both notes name the two values. Before: MatchScans failed, "found in none of the 15 clouds".
// (The figures over 30 seeds: `robocal bench scan-statistics --hide-precision
// --seeds 30`, docs/scan-pipeline.md.)
TEST(ScanNoiseFromData, AHiddenPrecisionCalibratesAsADeclaredOne) {
  const Scenario scenario = Paper3dScenario();
  const int seeds = testing::SeedsForThisBuild(3, 1);
  for (int seed = 1; seed <= seeds; ++seed) {
    SimulationOptions options;
    options.seed = static_cast<std::uint64_t>(seed);
    options.noise_m = 0.0005;
    options.pixel_stride = 8;
    const Simulation simulation = Simulate(scenario, options).value();
    std::vector<std::vector<Eigen::Vector3d>> clouds;
    for (const SimulatedCapture& capture : simulation.captures) clouds.push_back(capture.cloud_s);
    ScanCalibrationJob job;
    job.clouds_s = &clouds;
    const StatusOr<ScanCalibrationRun> declared = RunScanCalibration(simulation.dataset, job);
    ASSERT_TRUE(declared.ok()) << "seed " << seed << ": " << declared.message();
    EXPECT_FALSE(HasNoteWith(declared->result.notes, "sensor noise:")) << "seed " << seed;
    EXPECT_FALSE(HasNoteWith(declared->result.notes, "sigma_ref")) << "seed " << seed;
    EXPECT_NEAR(declared->noise.data_m / 0.0005, 1.0, 0.05) << "seed " << seed;

    const StatusOr<ScanCalibrationRun> hidden =
        RunScanCalibration(WithoutPrecision(simulation.dataset), job);
    ASSERT_TRUE(hidden.ok()) << "seed " << seed << ": " << hidden.message();
    EXPECT_NEAR(hidden->noise.stated_m, 0.0001, 1e-9) << "seed " << seed;
    EXPECT_NEAR(hidden->gate_sigma_m / 0.0005, 1.0, 0.05) << "seed " << seed;
    EXPECT_EQ(hidden->NumLeftOut(), declared->NumLeftOut()) << "seed " << seed;
    EXPECT_TRUE(HasNoteWith(hidden->result.notes, "sensor noise:")) << "seed " << seed;
    EXPECT_TRUE(HasNoteWith(hidden->result.notes, "sigma_ref")) << "seed " << seed;
    EXPECT_NEAR(hidden->result.sigma0 / 0.0005, 1.0, 0.05) << "seed " << seed;
    ASSERT_EQ(hidden->result.parameters.size(), declared->result.parameters.size());
    for (size_t p = 0; p < declared->result.parameters.size(); ++p) {
      const ParameterEstimate& a = declared->result.parameters[p];
      const ParameterEstimate& b = hidden->result.parameters[p];
      if (!a.estimated) continue;
      // The two runs pick other points (the edge margin scales with the
      // sigma, the spread over the faces then draws another ~500 per scan),
      // so the estimates differ by noise; each is within 4 sigma of the truth.
      double error = b.value - GetNamedValue(b.name, simulation.truth).value();
      if (b.unit == "rad") error = std::remainder(error, 2.0 * M_PI);
      EXPECT_LT(std::abs(error), 4.0 * b.std) << "seed " << seed << " " << b.name;
      EXPECT_NEAR(b.std / a.std, 1.0, 0.05) << "seed " << seed << " " << a.name;
    }
  }
}

}  // namespace
}  // namespace robocal
