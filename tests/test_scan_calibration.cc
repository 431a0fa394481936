// CalibrateScans (Gauss-Helmert, paper Section 6.3) on synthetic scans of the
// paper's 3D cell (support/synthetic_scan_scene.h): recovery of the truth,
// correspondences re-assigned, the corrections of eqs. (38)-(39), the
// degeneracy report, Gruen's test, the scan initialisation and bad input.
#include "robocal/scan_calibration.h"

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "robocal/f_distribution.h"
#include "robocal/file_io.h"
#include "robocal/initialization.h"
#include "robocal/result_io.h"
#include "robocal/kinematics.h"
#include "robocal/scan_plane_cost.h"
#include "support/parameter_errors.h"
#include "support/synthetic_scan_scene.h"

namespace robocal {
namespace {

using testing::MaxParameterError;

void PrintSummary(const char* what, const CalibrationResult& result, double error,
                  const std::string& worst) {
  std::printf("%s: n_x %d, r %d, iterations %d, outer %d, rms %.3g m, sigma0 %.3g m, "
              "max error %.3g (%s), %.3f s\n",
              what, result.num_unknowns, result.redundancy, result.iterations,
              result.outer_iterations, result.rms_distance_m, result.sigma0, error,
              worst.c_str(), result.timings.total_s);
}

TEST(ScanCalibration, NoiseFreeExactCorrespondencesRecoverTruthTo1e9) {
  for (std::uint64_t seed : {1u, 2u}) {
    testing::ScanSceneOptions options;
    options.seed = seed;
    const testing::ScanScene scene = testing::MakeScanScene(options);
    const SystemState start = testing::PerturbedScanStart(scene, 0.005, 0.02, seed + 100);
    const StatusOr<CalibrationResult> result =
        CalibrateScans(testing::ScanInputFor(scene, start, true), ScanCalibrationOptions());
    ASSERT_TRUE(result.ok()) << result.message();
    std::string worst;
    const double error = MaxParameterError(*result, scene.truth, &worst);
    PrintSummary("exact faces", *result, error, worst);

    // UR3e: 18 default offsets, hand-eye 6, world-base 6; depth scale/offset fixed.
    EXPECT_EQ(result->num_unknowns, 18 + 6 + 6);
    EXPECT_EQ(result->functional_model, "gauss_helmert");
    EXPECT_LT(error, 1e-9) << worst;
    EXPECT_LT(result->rms_distance_m, 1e-9);
    EXPECT_TRUE(result->converged) << result->solver_message;
    EXPECT_EQ(result->num_observations, 15 * 400);
    EXPECT_EQ(result->redundancy, result->num_observations - result->num_unknowns);
    EXPECT_EQ(static_cast<int>(result->scan_residuals.size()), result->num_observations);
    EXPECT_TRUE(result->correspondence_changes.empty());
  }
}

TEST(ScanCalibration, NoiseFreeReassignedCorrespondencesRecoverTruthTo1e6) {
  testing::ScanSceneOptions options;
  options.seed = 3;
  const testing::ScanScene scene = testing::MakeScanScene(options);
  // Start 5 mm / 0.6 deg off: some points start on the wrong face.
  const SystemState start = testing::PerturbedScanStart(scene, 0.005, 0.01, 33);
  const StatusOr<CalibrationResult> result =
      CalibrateScans(testing::ScanInputFor(scene, start, false), ScanCalibrationOptions());
  ASSERT_TRUE(result.ok()) << result.message();
  std::string worst;
  const double error = MaxParameterError(*result, scene.truth, &worst);
  PrintSummary("re-assigned faces", *result, error, worst);
  std::printf("changed per outer iteration:");
  for (int changed : result->correspondence_changes) std::printf(" %d", changed);
  std::printf("\n");
  EXPECT_LT(error, 1e-6) << worst;
  ASSERT_GE(result->correspondence_changes.size(), 2u);
  EXPECT_GT(result->correspondence_changes.front(), 0);  // the start was wrong for some points
  EXPECT_EQ(result->correspondence_changes.back(), 0);
  // The final faces are the true ones.
  int wrong = 0;
  for (const ScanPointResidual& r : result->scan_residuals) {
    wrong += r.face != scene.scans[static_cast<size_t>(r.scan)].faces[static_cast<size_t>(r.point)];
  }
  EXPECT_EQ(wrong, 0);
}

TEST(ScanCalibration, HandEyeOnlyRecoversTruth) {
  testing::ScanSceneOptions options;
  options.seed = 4;
  options.scans_per_station = 8;
  options.points_per_scan = 300;
  options.hand_eye_only = true;
  const testing::ScanScene scene = testing::MakeScanScene(options);
  const SystemState start = testing::PerturbedScanStart(scene, 0.01, 0.03, 7);
  const StatusOr<CalibrationResult> result =
      CalibrateScans(testing::ScanInputFor(scene, start, true), ScanCalibrationOptions());
  ASSERT_TRUE(result.ok()) << result.message();
  std::string worst;
  const double error = MaxParameterError(*result, scene.truth, &worst);
  PrintSummary("hand-eye only", *result, error, worst);
  EXPECT_EQ(result->num_unknowns, 12);
  EXPECT_LT(error, 1e-9) << worst;
}

// The paper's 3D cell with 8 scans of 200 points at 0.5 mm noise along the
// rays, calibrated from the truth with the true correspondences.
struct AlongRayCalibration {
  testing::ScanScene scene;
  ScanCalibrationInput input;
  StatusOr<CalibrationResult> result = Status::Error("not run");
};

AlongRayCalibration CalibrateAlongRayScene(std::uint64_t seed) {
  testing::ScanSceneOptions options;
  options.seed = seed;
  options.scans_per_station = 8;
  options.points_per_scan = 200;
  options.noise_m = 0.5e-3;
  options.along_ray = true;
  AlongRayCalibration run;
  run.scene = testing::MakeScanScene(options);
  run.input = testing::ScanInputFor(run.scene, run.scene.truth, true);
  run.result = CalibrateScans(run.input, ScanCalibrationOptions());
  return run;
}

// v = Q_ll B^T k (eqs. 38-39) moves each measured point onto its plane:
// f(x^, m + v) = 0 to first order, and sum v^T P v = sigma0^2 r (eq. 37).
TEST(ScanCalibration, CorrectionsPutThePointsOnTheirPlanes) {
  const AlongRayCalibration run = CalibrateAlongRayScene(5);
  const testing::ScanScene& scene = run.scene;
  const ScanCalibrationInput& input = run.input;
  const StatusOr<CalibrationResult>& result = run.result;
  ASSERT_TRUE(result.ok()) << result.message();
  const SystemState& x = result->state;
  const double reference_variance = ReferenceVariance(input, true);
  double vPv = 0.0;
  for (const ScanPointResidual& r : result->scan_residuals) {
    const ScanObservations& scan = scene.scans[static_cast<size_t>(r.scan)];
    const Eigen::Vector3d m = scan.points_s[static_cast<size_t>(r.point)];
    const Rigid3d T_w_s = SensorFromWorld(x.T_s_t(), x.T_b_t(*scan.joints), x.T_b_w(0)).Inverse();
    const SurfaceFace& face = scene.target->Faces()[static_cast<size_t>(r.face)];
    EXPECT_NEAR(face.normal_w.dot(T_w_s * m) - face.offset_m, r.distance_m, 1e-15);
    // The corrected point lies on the plane (to the outer iterations' tolerance).
    EXPECT_LT(std::abs(face.normal_w.dot(T_w_s * (m + r.correction_m)) - face.offset_m), 1e-12);
    const Eigen::Matrix3d Q = scene.sensor->PointCovariance(m) / reference_variance;
    vPv += r.correction_m.dot(Q.inverse() * r.correction_m);
  }
  EXPECT_NEAR(std::sqrt(vPv / result->redundancy), result->sigma0, 1e-6 * result->sigma0);
}

// The corrections move the measured points towards the true surface: with
// the true pose (not the estimate), the corrected points m + v lie within
// the estimation error of the true planes, the measured ones at the noise.
TEST(ScanCalibration, CorrectedPointsLieOnTheTrueSurfaceWithinTheEstimationError) {
  const AlongRayCalibration run = CalibrateAlongRayScene(6);
  const testing::ScanScene& scene = run.scene;
  const StatusOr<CalibrationResult>& result = run.result;
  ASSERT_TRUE(result.ok()) << result.message();
  const SystemState& truth = scene.truth;
  double measured = 0.0, corrected = 0.0;
  for (const ScanPointResidual& r : result->scan_residuals) {
    const ScanObservations& scan = scene.scans[static_cast<size_t>(r.scan)];
    const Eigen::Vector3d m = scan.points_s[static_cast<size_t>(r.point)];
    const Rigid3d T_w_s =
        SensorFromWorld(truth.T_s_t(), truth.T_b_t(*scan.joints), truth.T_b_w(0)).Inverse();
    const SurfaceFace& face = scene.target->Faces()[static_cast<size_t>(r.face)];
    const double d_measured = face.normal_w.dot(T_w_s * m) - face.offset_m;
    const double d_corrected = face.normal_w.dot(T_w_s * (m + r.correction_m)) - face.offset_m;
    measured += d_measured * d_measured;
    corrected += d_corrected * d_corrected;
  }
  const double n = static_cast<double>(result->scan_residuals.size());
  measured = std::sqrt(measured / n);
  corrected = std::sqrt(corrected / n);
  std::printf("RMS distance to the true planes: measured %.4f mm, corrected %.4f mm\n",
              measured * 1e3, corrected * 1e3);
  EXPECT_GT(measured, 1e-5);
  EXPECT_LT(corrected, 0.2 * measured);
}

// r = (number of conditions) - (number of unknowns) (Section 6.3), counted
// here from the residual list and the estimated names; Gruen's thresholds
// are the F(1, r) quantiles at that r.
TEST(ScanCalibration, RedundancyIsConditionsMinusUnknowns) {
  testing::ScanSceneOptions options;
  options.seed = 7;
  options.scans_per_station = 8;
  options.points_per_scan = 150;
  options.noise_m = 0.2e-3;
  const testing::ScanScene scene = testing::MakeScanScene(options);
  const StatusOr<CalibrationResult> result =
      CalibrateScans(testing::ScanInputFor(scene, scene.truth, true), ScanCalibrationOptions());
  ASSERT_TRUE(result.ok()) << result.message();
  const int conditions = static_cast<int>(result->scan_residuals.size());
  const int unknowns = static_cast<int>(result->estimated_names.size());
  ASSERT_GT(unknowns, 20);
  EXPECT_EQ(result->num_observations, conditions);
  EXPECT_EQ(result->num_unknowns, unknowns);
  EXPECT_EQ(result->redundancy, conditions - unknowns);
  EXPECT_NEAR(result->F_threshold_alpha_01, FDistributionQuantile(0.99, 1.0, conditions - unknowns),
              1e-9);
  EXPECT_NEAR(result->F_threshold_alpha_001,
              FDistributionQuantile(0.999, 1.0, conditions - unknowns), 1e-9);
}

// sigma0^2 = sum_i w_i d_i^2 / (conditions - unknowns) (eq. 37), with the
// weight of a condition w_i = 1 / (B_i Q_ll,i B_i^T), B_i = n_w^T R_w_s, from
// the sensor's point covariance, all computed here.
TEST(ScanCalibration, Sigma0IsTheWeightedSquareSumOverConditionsMinusUnknowns) {
  const AlongRayCalibration run = CalibrateAlongRayScene(8);
  const testing::ScanScene& scene = run.scene;
  const ScanCalibrationInput& input = run.input;
  const StatusOr<CalibrationResult>& result = run.result;
  ASSERT_TRUE(result.ok()) << result.message();
  const SystemState& x = result->state;
  const double reference_variance = ReferenceVariance(input, true);
  double wdd = 0.0;
  for (const ScanPointResidual& r : result->scan_residuals) {
    const ScanObservations& scan = scene.scans[static_cast<size_t>(r.scan)];
    const Eigen::Vector3d m = scan.points_s[static_cast<size_t>(r.point)];
    const Rigid3d T_w_s = SensorFromWorld(x.T_s_t(), x.T_b_t(*scan.joints), x.T_b_w(0)).Inverse();
    const SurfaceFace& face = scene.target->Faces()[static_cast<size_t>(r.face)];
    const Eigen::RowVector3d B = face.normal_w.transpose() * T_w_s.rotation;
    const Eigen::Matrix3d Q = scene.sensor->PointCovariance(m) / reference_variance;
    wdd += r.distance_m * r.distance_m / (B * Q * B.transpose())(0, 0);
  }
  const double r = static_cast<double>(result->scan_residuals.size() - result->estimated_names.size());
  std::printf("sigma0 %.6f mm, from the conditions here %.6f mm\n", result->sigma0 * 1e3,
              std::sqrt(wdd / r) * 1e3);
  EXPECT_NEAR(result->sigma0, std::sqrt(wdd / r), 1e-4 * result->sigma0);
}

TEST(ScanCalibration, DegeneratePoseSetIsReported) {
  testing::ScanSceneOptions options;
  options.seed = 6;
  options.scans_per_station = 10;
  options.points_per_scan = 200;
  options.hand_eye_only = true;
  options.translations_only = true;
  const testing::ScanScene scene = testing::MakeScanScene(options);
  const StatusOr<CalibrationResult> result = CalibrateScans(
      testing::ScanInputFor(scene, testing::PerturbedScanStart(scene, 0.002, 0.01, 9), true),
      ScanCalibrationOptions());
  ASSERT_FALSE(result.ok()) << "sigma0 " << result->sigma0;
  std::printf("%s\n", result.message().c_str());
  EXPECT_EQ(result.message().rfind("degenerate pose set: undetermined parameter combinations: ", 0),
            0u);
  EXPECT_NE(result.message().find("hand_eye.t"), std::string::npos);
  EXPECT_NE(result.message().find("world_base[0].t"), std::string::npos);

  options.translations_only = false;
  const testing::ScanScene regular_scene = testing::MakeScanScene(options);
  const StatusOr<CalibrationResult> regular = CalibrateScans(
      testing::ScanInputFor(regular_scene, testing::PerturbedScanStart(regular_scene, 0.002, 0.01, 9), true),
      ScanCalibrationOptions());
  EXPECT_TRUE(regular.ok()) << regular.message();
}

// Gruen's test: with the depth scale freed, its truth 0 is not significant
// (T below F(0.99; 1, r): at alpha = 0.01 at most one false alarm in 6
// seeds), while Table-1 joint errors (up to 0.2 mm, 0.05 deg) are, some
// highly.
TEST(ScanCalibration, GruenTestFlagsAnInsignificantParameter) {
  int false_alarms = 0;
  for (std::uint64_t seed = 7; seed < 13; ++seed) {
    testing::ScanSceneOptions options;
    options.seed = seed;
    options.noise_m = 0.5e-3;
    const testing::ScanScene scene = testing::MakeScanScene(options);
    ScanCalibrationInput input = testing::ScanInputFor(scene, scene.truth, true);
    input.estimated.push_back("camera.depth_scale");
    const StatusOr<CalibrationResult> result = CalibrateScans(input, ScanCalibrationOptions());
    ASSERT_TRUE(result.ok()) << result.message();
    int highly = 0;
    for (const ParameterEstimate& p : result->parameters) {
      if (p.name == "camera.depth_scale") {
        std::printf("seed %llu: camera.depth_scale = %.3g +- %.3g, T = %.2f, F(0.99) = %.2f\n",
                    static_cast<unsigned long long>(seed), p.value, p.std, p.T,
                    result->F_threshold_alpha_01);
        EXPECT_TRUE(p.estimated);
        EXPECT_EQ(p.significant, p.T > result->F_threshold_alpha_01);
        false_alarms += p.significant;
      }
      if (p.estimated && p.name.rfind("joint", 0) == 0) highly += p.highly_significant;
    }
    EXPECT_GE(highly, 3) << "seed " << seed;
  }
  EXPECT_LE(false_alarms, 1);
}

TEST(ScanInitialization, DaniilidisPerStationAndAveragedWorldBaseReachTheTruth) {
  testing::ScanSceneOptions options;
  options.seed = 8;
  options.num_stations = 2;
  options.scans_per_station = 8;
  options.points_per_scan = 100;
  options.offset_factor = 0.0;  // exact kinematics: the poses are exact, so is the start
  const testing::ScanScene scene = testing::MakeScanScene(options);
  SystemState start = scene.truth;
  start.hand_eye.setZero();
  for (Pose6d& pose : start.world_base) pose.setZero();
  const StatusOr<InitializationResult> init =
      InitializeScanPoses(testing::ScanInputFor(scene, start, true));
  ASSERT_TRUE(init.ok()) << init.message();
  const Rigid3d T_s_t = init->state.T_s_t();
  EXPECT_LT((T_s_t.translation - scene.truth.T_s_t().translation).norm(), 1e-9);
  EXPECT_LT(RotationAngleBetween(T_s_t.rotation, scene.truth.T_s_t().rotation), 1e-9);
  for (int l = 0; l < 2; ++l) {
    EXPECT_LT((init->state.T_b_w(l).translation - scene.truth.T_b_w(l).translation).norm(), 1e-9);
    EXPECT_LT(RotationAngleBetween(init->state.T_b_w(l).rotation, scene.truth.T_b_w(l).rotation),
              1e-9);
  }
}

TEST(ScanInitialization, StartFromMatchedPosesConvergesWithTableOneErrors) {
  testing::ScanSceneOptions options;
  options.seed = 9;
  options.noise_m = 0.5e-3;
  const testing::ScanScene scene = testing::MakeScanScene(options);
  SystemState start = testing::PerturbedScanStart(scene, 0.0, 0.0, 1);  // estimated offsets 0
  start.hand_eye.setZero();
  start.world_base[0].setZero();
  const StatusOr<InitializationResult> init =
      InitializeScanPoses(testing::ScanInputFor(scene, start, true));
  ASSERT_TRUE(init.ok()) << init.message();
  // The start is within the joint-error effects (~1 mm) of the truth.
  EXPECT_LT((init->state.T_s_t().translation - scene.truth.T_s_t().translation).norm(), 5e-3);
  const StatusOr<CalibrationResult> result = CalibrateScans(
      testing::ScanInputFor(scene, init->state, false), ScanCalibrationOptions());
  ASSERT_TRUE(result.ok()) << result.message();
  EXPECT_NEAR(result->sigma0, 0.5e-3, 0.025e-3);
}

TEST(ScanCalibration, BadInputNamesTheScanAndTheField) {
  testing::ScanSceneOptions options;
  options.seed = 10;
  options.scans_per_station = 3;
  options.points_per_scan = 50;
  const testing::ScanScene scene = testing::MakeScanScene(options);
  ScanCalibrationInput input = testing::ScanInputFor(scene, scene.truth, true);
  input.scans[1].faces.pop_back();
  StatusOr<CalibrationResult> result = CalibrateScans(input, ScanCalibrationOptions());
  ASSERT_FALSE(result.ok());
  EXPECT_NE(result.message().find("stations[0].scans[1]: 49 faces for 50 points"), std::string::npos)
      << result.message();

  input = testing::ScanInputFor(scene, scene.truth, true);
  input.scans[2].points_s[3].x() = std::nan("");
  result = CalibrateScans(input, ScanCalibrationOptions());
  ASSERT_FALSE(result.ok());
  EXPECT_NE(result.message().find("stations[0].scans[2]: points: expected finite"), std::string::npos)
      << result.message();

  input = testing::ScanInputFor(scene, scene.truth, false);
  input.assign_face = nullptr;
  result = CalibrateScans(input, ScanCalibrationOptions());
  ASSERT_FALSE(result.ok());
  EXPECT_NE(result.message().find("no faces given and no face assignment"), std::string::npos);

  input = testing::ScanInputFor(scene, scene.truth, true);
  input.scans[0].station = 3;
  result = CalibrateScans(input, ScanCalibrationOptions());
  ASSERT_FALSE(result.ok());
  EXPECT_NE(result.message().find("station 3 has no world_base pose"), std::string::npos);
}

}  // namespace
}  // namespace robocal

namespace robocal {
namespace {

// result.json holds a scan result: sigma0 in metres, d and v per point, the
// correspondence changes; a broken scan_residuals entry names the field.
TEST(ScanCalibration, ResultJsonRoundTrip) {
  testing::ScanSceneOptions options;
  options.seed = 60;
  options.scans_per_station = 5;
  options.points_per_scan = 80;
  options.noise_m = 0.5e-3;
  const testing::ScanScene scene = testing::MakeScanScene(options);
  const StatusOr<CalibrationResult> result = CalibrateScans(
      testing::ScanInputFor(scene, testing::PerturbedScanStart(scene, 0.002, 0.005, 1), false),
      ScanCalibrationOptions());
  ASSERT_TRUE(result.ok()) << result.message();
  const std::string path = std::string(::testing::TempDir()) + "/robocal_scan_result.json";
  ASSERT_TRUE(WriteCalibrationResult(*result, "", path).ok());
  const StatusOr<CalibrationResult> back = ReadCalibrationResult(path);
  ASSERT_TRUE(back.ok()) << back.message();
  EXPECT_EQ(back->functional_model, "gauss_helmert");
  EXPECT_DOUBLE_EQ(back->sigma0, result->sigma0);
  EXPECT_DOUBLE_EQ(back->rms_distance_m, result->rms_distance_m);
  EXPECT_EQ(back->outer_iterations, result->outer_iterations);
  EXPECT_EQ(back->correspondence_changes, result->correspondence_changes);
  ASSERT_EQ(back->scan_residuals.size(), result->scan_residuals.size());
  for (size_t k = 0; k < back->scan_residuals.size(); ++k) {
    const ScanPointResidual& a = result->scan_residuals[k];
    const ScanPointResidual& b = back->scan_residuals[k];
    EXPECT_EQ(a.scan, b.scan);
    EXPECT_EQ(a.point, b.point);
    EXPECT_EQ(a.face, b.face);
    EXPECT_DOUBLE_EQ(a.distance_m, b.distance_m);
    EXPECT_LT((a.correction_m - b.correction_m).norm(), 1e-18);
  }
  // A truncated correction vector: one message naming the file and the field.
  std::string text = ReadTextFile(path).value();
  const size_t at = text.find("\"correction_m\"");
  ASSERT_NE(at, std::string::npos);
  const size_t open = text.find('[', at);
  const size_t comma = text.find(',', open);
  text.erase(open + 1, comma - open);  // drop the first coordinate
  ASSERT_TRUE(WriteFileAtomically(path, text).ok());
  const StatusOr<CalibrationResult> broken = ReadCalibrationResult(path);
  ASSERT_FALSE(broken.ok());
  EXPECT_NE(broken.message().find(path), std::string::npos) << broken.message();
  EXPECT_NE(broken.message().find("correction_m"), std::string::npos) << broken.message();
}

}  // namespace
}  // namespace robocal
