// The whole 3D pipeline (scan_pipeline.h) on the paper-3d cell, simulated in
// memory (share/scenarios/paper_3d.json): the two defects of issue 8 that
// `bench paper-3d` and `bench scan-statistics --depth-scale` measure
// (docs/scan-pipeline.md "Robustness at high noise", "Depth scale").
//
// - At 2 mm noise the global matching used to accept a flipped pose (about
//   11 mm and 177 deg from the truth) because it passes every acceptance test
//   by itself; one flipped scan among a station's first three ruined the
//   Daniilidis initialisation (metres off) and the run failed. Every scan
//   the pipeline uses must now be right.
// - A free depth scale (camera.depth_scale) injected into the true sensor is
//   recovered without bias: the mean over the seeds within 3 standard errors
//   of the truth, every seed within 4 sigma (the matcher's 3D-grid
//   subsampling gave (2.90 +- 0.08)e-3 for 4e-3 on the same cell, 13
//   standard errors low).
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "robocal/plugin_context.h"
#include "robocal/rigid3.h"
#include "robocal/scan_pipeline.h"
#include "robocal/share_files.h"
#include "robocal/simulator.h"
#include "support/build_flavour.h"

namespace robocal {
namespace {

Scenario Paper3dScenario() {
  const StatusOr<std::string> file = FindShareFile("scenarios/paper_3d.json");
  EXPECT_TRUE(file.ok()) << file.message();
  StatusOr<Scenario> scenario = LoadScenario(file.value());
  EXPECT_TRUE(scenario.ok()) << scenario.message();
  return scenario.value();
}

std::vector<std::vector<Eigen::Vector3d>> CloudsOf(const Simulation& simulation) {
  std::vector<std::vector<Eigen::Vector3d>> clouds;
  for (const SimulatedCapture& capture : simulation.captures) clouds.push_back(capture.cloud_s);
  return clouds;
}

// Seed 2 at 2 mm is the bench's seed whose first three global matches held a
// flipped pose (captures 2, 5 and 7 were accepted flipped); seed 1 failed too.
TEST(ScanPipelineRobustness, EveryMatchedScanIsRightAtTwoMillimetres) {
  const Scenario scenario = Paper3dScenario();
  // Both seeds are regressions; the sanitized tree runs seed 2, whose flips
  // took the most code (support/build_flavour.h).
  const std::vector<std::uint64_t> seeds =
      testing::kSanitizedBuild ? std::vector<std::uint64_t>{2} : std::vector<std::uint64_t>{1, 2};
  for (const std::uint64_t seed : seeds) {
    SimulationOptions options;
    options.seed = seed;
    options.noise_m = 0.002;
    const Simulation simulation = Simulate(scenario, options).value();
    const std::vector<std::vector<Eigen::Vector3d>> clouds = CloudsOf(simulation);
    ScanCalibrationJob job;
    job.clouds_s = &clouds;
    const StatusOr<MatchedScans> matched = MatchScans(simulation.dataset, job);
    ASSERT_TRUE(matched.ok()) << matched.message();
    int used = 0;
    for (size_t c = 0; c < matched->matches.size(); ++c) {
      const ScanMatch& match = matched->matches[c];
      if (!match.found) continue;
      ++used;
      const Rigid3d& truth = simulation.captures[c].T_s_w;
      const double position_mm = (match.T_s_w.translation - truth.translation).norm() * 1e3;
      const double angle_deg = RotationAngleBetween(match.T_s_w.rotation, truth.rotation) * 180.0 / M_PI;
      // At every 4th ray and 2 mm the scan fixes the rotation to about 0.15-0.25 deg.
      EXPECT_LT(position_mm, 2.0) << "seed " << seed << " capture " << c << " ("
                                  << angle_deg << " deg)";
      EXPECT_LT(angle_deg, 1.5) << "seed " << seed << " capture " << c;
    }
    EXPECT_GE(used, 12) << "seed " << seed;
    // And the run completes (it failed for both seeds with the flips).
    const StatusOr<ScanCalibrationRun> run = RunScanCalibration(simulation.dataset, job);
    EXPECT_TRUE(run.ok()) << "seed " << seed << ": " << run.message();
  }
}

// 16 scans at every 8th ray, 0.2 mm noise (the cell of docs/discovery.md),
// camera.depth_scale free, 4e-3 injected; 6 seeds.
TEST(ScanPipelineRobustness, FreeDepthScaleIsUnbiasedOverSeeds) {
  constexpr double kDepthScale = 4e-3;
  Scenario scenario = Paper3dScenario();
  scenario.camera_truth["depth_scale"] += kDepthScale;
  double error_sum = 0.0, variance_sum = 0.0;
  int seeds = 0;
  // The sanitized tree runs 2 of the 6 seeds and leaves out the mean over
  // them (support/build_flavour.h); the 4-sigma bound holds seed by seed.
  const int num_seeds = testing::SeedsForThisBuild(6, 2);
  for (std::uint64_t seed = 1; seed <= static_cast<std::uint64_t>(num_seeds); ++seed) {
    SimulationOptions options;
    options.seed = seed;
    options.noise_m = 0.0002;
    options.poses = 16;
    options.pixel_stride = 8;
    const Simulation simulation = Simulate(scenario, options).value();
    const std::vector<std::vector<Eigen::Vector3d>> clouds = CloudsOf(simulation);
    ScanCalibrationJob job;
    job.clouds_s = &clouds;
    job.free = {"camera.depth_scale"};
    const StatusOr<ScanCalibrationRun> run = RunScanCalibration(simulation.dataset, job);
    ASSERT_TRUE(run.ok()) << "seed " << seed << ": " << run.message();
    bool found = false;
    for (const ParameterEstimate& p : run->result.parameters) {
      if (p.name != "camera.depth_scale") continue;
      found = true;
      ASSERT_TRUE(p.estimated);
      const double error = p.value - kDepthScale;
      std::printf("seed %d: depth scale %.4g +- %.2g (error %.2f sigma)\n", static_cast<int>(seed),
                  p.value, p.std, error / p.std);
      EXPECT_LT(std::abs(error), 4.0 * p.std) << "seed " << seed;
      error_sum += error;
      variance_sum += p.std * p.std;
      ++seeds;
    }
    ASSERT_TRUE(found) << "camera.depth_scale not in the result";
  }
  if (!testing::ChecksStatisticsOverSeeds()) return;
  const double mean_error = error_sum / seeds;
  const double standard_error = std::sqrt(variance_sum / seeds) / std::sqrt(double(seeds));
  std::printf("mean error %.3g = %.2f standard errors of the mean\n", mean_error,
              mean_error / standard_error);
  EXPECT_LT(std::abs(mean_error), 3.0 * standard_error);
}

// Issue 25: the clean simulated cell (paper-3d, seed 1, the scenario's every
// 4th ray) warned "the hand-eye and world-base poses do not reproduce the
// matched pose of 2 of 15 scans by 10 mm / 5 deg (worst
// stations[0].captures[7]: 11.2 mm, 0.0848 deg): a wrong or flipped match?":
// Daniilidis's start translation, not the matches, was millimetres off.
// The check is made at the calibrated poses, which reproduce every right
// match; the start's disagreement only explains a failed adjustment.
TEST(ScanPipelineRobustness, TheCleanCellDoesNotWarnOfAWrongMatch) {
  const Scenario scenario = Paper3dScenario();
  SimulationOptions options;
  options.seed = 1;
  const Simulation simulation = Simulate(scenario, options).value();
  const std::vector<std::vector<Eigen::Vector3d>> clouds = CloudsOf(simulation);
  ScanCalibrationJob job;
  job.clouds_s = &clouds;
  const StatusOr<ScanCalibrationRun> run = RunScanCalibration(simulation.dataset, job);
  ASSERT_TRUE(run.ok()) << run.message();
  EXPECT_EQ(run->NumLeftOut(), 0);
  for (const std::string& note : run->initialization_notes) {
    EXPECT_EQ(note.find("do not reproduce"), std::string::npos) << note;
  }
  // Every matched pose is right (so a warning would have been false).
  for (size_t c = 0; c < run->input.scans.size(); ++c) {
    const Rigid3d& truth = simulation.captures[c].T_s_w;
    const Rigid3d& matched = run->input.scans[c].T_s_w.value();
    EXPECT_LT((matched.translation - truth.translation).norm(), 1e-3) << "capture " << c;
  }
}

}  // namespace
}  // namespace robocal
