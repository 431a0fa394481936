// The 3D evaluation metrics (paper Section 7.2, eq. 42) on the paper's 3D
// cell: the reference pose, E_RMS against the reference planes, E_T / E_R,
// the truth scoring 0, and the calibrated model far below the nominal one.
// Scans come from support/synthetic_scan_scene.h (points on the faces) with
// a perfect matching (the true object pose and faces), so the metrics
// measure the models alone.
#include "robocal/scan_evaluation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "robocal/scan_calibration.h"
#include "support/synthetic_scan_scene.h"

namespace robocal {
namespace {

// A sensor with 0.1 mm noise and a perfect matcher: the scan at the true pose.
ScanAcquisition PerfectScans(const testing::ScanScene& scene, bool noisy, std::uint64_t seed) {
  return [&scene, noisy, seed](const Rigid3d& T_s_w, int pose, int step) -> StatusOr<MatchedScan> {
    std::mt19937_64 rng(seed * 1000 + static_cast<std::uint64_t>(10 * pose + step));
    MatchedScan scan;
    scan.T_s_w = T_s_w;
    testing::SampleFacePoints(*scene.target, *scene.sensor, T_s_w, 300, noisy, &rng,
                              &scan.points_s, &scan.faces);
    if (scan.points_s.empty()) return Status::Error("the object is not in the scan");
    return scan;
  };
}

ScanEvaluationOptions Options() {
  ScanEvaluationOptions options;
  options.poses = 6;
  options.distance = 0.4;
  options.centre_w = Eigen::Vector3d(0.0, 0.0, -0.015);
  return options;
}

TEST(ScanEvaluation, ReferencePoseLooksStraightDownAtTheCentre) {
  const Eigen::Vector3d centre(0.01, -0.02, -0.015);
  const Rigid3d T_s2_w = ScanReferencePose(centre, 0.4);
  EXPECT_LT((T_s2_w * centre - Eigen::Vector3d(0, 0, 0.4)).norm(), 1e-15);
  EXPECT_LT((T_s2_w.rotation * Eigen::Vector3d::UnitZ() + Eigen::Vector3d::UnitZ()).norm(), 1e-15);
}

TEST(ScanEvaluation, RmsIsTheRmsOfThePointToReferencePlaneDistances) {
  const std::vector<WorldPlane> planes = {{Eigen::Vector3d::UnitZ(), 0.0},
                                          {Eigen::Vector3d::UnitX(), 0.01}};
  const Rigid3d T_s2_w = ScanReferencePose(Eigen::Vector3d::Zero(), 0.4);
  MatchedScan scan;
  scan.T_s_w = T_s2_w;
  // Points 1 mm and 2 mm off their planes in w, moved into s by T_s2_w.
  scan.points_s = {T_s2_w * Eigen::Vector3d(0.003, 0.0, 0.001),
                   T_s2_w * Eigen::Vector3d(0.012, 0.005, -0.01), T_s2_w * Eigen::Vector3d(1, 1, 1)};
  scan.faces = {0, 1, -1};
  int n = 0;
  const StatusOr<double> rms = ScanEvaluationRms(planes, T_s2_w, scan, &n);
  ASSERT_TRUE(rms.ok()) << rms.message();
  EXPECT_EQ(n, 2);
  EXPECT_NEAR(*rms, std::sqrt((1e-6 + 4e-6) / 2), 1e-15);
  // E_T, E_R of a 1 mm / 0.1 deg pose difference.
  scan.T_s_w = T_s2_w * Rigid3d(Eigen::AngleAxisd(0.1 * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix(),
                                Eigen::Vector3d(0.001, 0, 0));
  const StatusOr<ScanPoseEvaluation> pose = ScoreReferenceScan(planes, T_s2_w, scan);
  ASSERT_TRUE(pose.ok());
  EXPECT_NEAR(pose->E_R_rad, 0.1 * M_PI / 180, 1e-12);
  // E_T averages |t(D)| and |t(T_s2_w^-1 T^extr)|; the second is 1 mm exactly,
  // the first 1 mm plus the 0.1 deg rotation acting on the 0.4 m lever.
  EXPECT_GT(pose->E_T_m, 1.0e-3);
  EXPECT_LT(pose->E_T_m, 1.0e-3 + 0.5 * 0.4 * 0.1 * M_PI / 180 + 1e-6);
  scan.faces = {-1, -1, -1};
  EXPECT_FALSE(ScanEvaluationRms(planes, T_s2_w, scan, &n).ok());
}

TEST(ScanEvaluation, TheTrueModelScoresZeroAndTheCalibratedOneBeatsTheNominal) {
  testing::ScanSceneOptions scene_options;
  scene_options.seed = 50;
  scene_options.noise_m = 0.1e-3;
  const testing::ScanScene scene = testing::MakeScanScene(scene_options);
  const ScanEvaluationOptions options = Options();
  const std::vector<WorldPlane> planes = PlanesOfFaces(scene.target->Faces());
  const StatusOr<std::vector<Rigid3d>> flange = DrawScanEvaluationPoses(
      scene.truth, scene.sensor->MinRange(), scene.sensor->MaxRange(), options);
  ASSERT_TRUE(flange.ok()) << flange.message();
  ASSERT_EQ(flange->size(), 6u);

  // The truth, noise-free scans: every metric 0 (E_RMS < 1e-6 mm).
  const StatusOr<ScanModelEvaluation> truth = EvaluateScanModel(
      "truth", scene.truth, scene.truth, planes, *flange, options, PerfectScans(scene, false, 1));
  ASSERT_TRUE(truth.ok()) << truth.message();
  EXPECT_EQ(truth->poses.size(), 6u);
  EXPECT_LT(truth->mean_E_RMS_m, 1e-9);
  EXPECT_LT(truth->mean_E_T_m, 1e-9);
  EXPECT_LT(truth->mean_E_R_rad, 1e-9);

  // Nominal: offsets 0, hand-eye / world-base adjusted to the same scans.
  SystemState nominal_start = scene.truth;
  std::fill(nominal_start.offsets.begin(), nominal_start.offsets.end(), 0.0);
  ScanCalibrationInput nominal_input = testing::ScanInputFor(scene, nominal_start, true);
  nominal_input.estimated = DefaultFreeParameterNames(nominal_start, false);
  const StatusOr<CalibrationResult> nominal = CalibrateScans(nominal_input, ScanCalibrationOptions());
  ASSERT_TRUE(nominal.ok()) << nominal.message();
  const StatusOr<CalibrationResult> calibrated = CalibrateScans(
      testing::ScanInputFor(scene, nominal_start, true), ScanCalibrationOptions());
  ASSERT_TRUE(calibrated.ok()) << calibrated.message();

  const StatusOr<ScanModelEvaluation> nominal_score = EvaluateScanModel(
      "nominal", scene.truth, nominal->state, planes, *flange, options, PerfectScans(scene, false, 2));
  const StatusOr<ScanModelEvaluation> calibrated_score =
      EvaluateScanModel("calibrated", scene.truth, calibrated->state, planes, *flange, options,
                        PerfectScans(scene, false, 2));
  ASSERT_TRUE(nominal_score.ok()) << nominal_score.message();
  ASSERT_TRUE(calibrated_score.ok()) << calibrated_score.message();
  std::printf("E_RMS nominal %.3f mm -> calibrated %.3f mm; E_T %.3f -> %.3f mm; E_R %.4f -> %.4f deg\n",
              nominal_score->mean_E_RMS_m * 1e3, calibrated_score->mean_E_RMS_m * 1e3,
              nominal_score->mean_E_T_m * 1e3, calibrated_score->mean_E_T_m * 1e3,
              nominal_score->mean_E_R_rad * 180 / M_PI, calibrated_score->mean_E_R_rad * 180 / M_PI);
  EXPECT_LT(calibrated_score->mean_E_RMS_m, 0.15 * nominal_score->mean_E_RMS_m);
  EXPECT_LT(calibrated_score->mean_E_T_m, nominal_score->mean_E_T_m);
  EXPECT_LT(calibrated_score->mean_E_R_rad, nominal_score->mean_E_R_rad);
}


// A pose whose scan cannot be taken is left out with a note naming it, and
// the means are over the poses that were scored, not over the attempted ones.
void ExpectMeansOverScoredPoses(const std::vector<int>& failing_poses, int failing_step) {
  testing::ScanSceneOptions scene_options;
  scene_options.seed = 51;
  scene_options.noise_m = 0.1e-3;
  const testing::ScanScene scene = testing::MakeScanScene(scene_options);
  const ScanEvaluationOptions options = Options();
  const std::vector<WorldPlane> planes = PlanesOfFaces(scene.target->Faces());
  const StatusOr<std::vector<Rigid3d>> flange = DrawScanEvaluationPoses(
      scene.truth, scene.sensor->MinRange(), scene.sensor->MaxRange(), options);
  ASSERT_TRUE(flange.ok()) << flange.message();
  // A model that is not the truth, so that every pose scores above zero.
  SystemState model = scene.truth;
  for (double& offset : model.offsets) offset += 2e-4;
  const ScanAcquisition perfect = PerfectScans(scene, true, 3);
  const ScanAcquisition acquire = [&](const Rigid3d& T_s_w, int pose, int step)
      -> StatusOr<MatchedScan> {
    const bool fails = step == failing_step &&
                       std::find(failing_poses.begin(), failing_poses.end(), pose) !=
                           failing_poses.end();
    if (fails) return Status::Error("no scan (test)");
    return perfect(T_s_w, pose, step);
  };
  const StatusOr<ScanModelEvaluation> evaluation =
      EvaluateScanModel("model", scene.truth, model, planes, *flange, options, acquire);
  ASSERT_TRUE(evaluation.ok()) << evaluation.message();
  const size_t scored = flange->size() - failing_poses.size();
  ASSERT_EQ(evaluation->poses.size(), scored);
  double E_RMS = 0.0, E_T = 0.0, E_R = 0.0;
  for (const ScanPoseEvaluation& pose : evaluation->poses) {
    EXPECT_GT(pose.E_RMS_m, 0.0);
    E_RMS += pose.E_RMS_m;
    E_T += pose.E_T_m;
    E_R += pose.E_R_rad;
  }
  const double n = static_cast<double>(scored);
  EXPECT_NEAR(evaluation->mean_E_RMS_m, E_RMS / n, 1e-15);
  EXPECT_NEAR(evaluation->mean_E_T_m, E_T / n, 1e-15);
  EXPECT_NEAR(evaluation->mean_E_R_rad, E_R / n, 1e-15);
  ASSERT_EQ(evaluation->notes.size(), failing_poses.size());
  for (size_t k = 0; k < failing_poses.size(); ++k) {
    const std::string pose = "pose " + std::to_string(failing_poses[k] + 1) + ":";
    EXPECT_NE(evaluation->notes[k].find(pose), std::string::npos) << evaluation->notes[k];
  }
}

TEST(ScanEvaluation, MeansAreOverTheScoredPosesWhenAStartScanFails) {
  ExpectMeansOverScoredPoses({2}, 1);
}

TEST(ScanEvaluation, MeansAreOverTheScoredPosesWhenReferenceScansFail) {
  ExpectMeansOverScoredPoses({0, 4}, 2);
}

}  // namespace
}  // namespace robocal
