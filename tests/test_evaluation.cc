// Evaluation metrics (paper Section 7.1) and the pose estimation they use.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "robocal/evaluation.h"
#include "robocal/plate_pose.h"
#include "robocal/plugin_context.h"
#include "robocal/simulator.h"

namespace robocal {
namespace {

struct Cell {
  Scenario scenario;
  Simulation simulation;
  std::unique_ptr<ProjectiveSensor> sensor;
};

Cell MakeCell() {
  Cell cell;
  cell.scenario = LoadDefaultScenario().value();
  SimulationOptions options;
  options.seed = 8;
  options.poses = 3;
  cell.simulation = Simulate(cell.scenario, options).value();
  cell.sensor = CreateScenarioSensor(cell.scenario).value();
  return cell;
}

EvaluationOptions Options(const Scenario& scenario, int poses) {
  EvaluationOptions options;
  options.poses = poses;
  options.distance = 0.5;
  options.seed = 5;
  options.sampling = scenario.poses;
  return options;
}

// T <- exp(w, v) T with exp(w) the rotation by |w| about w.
Rigid3d Perturb(const Rigid3d& T, const Eigen::Matrix<double, 6, 1>& delta) {
  const Eigen::Vector3d w = delta.tail<3>();
  const Eigen::Matrix3d rotation =
      w.norm() > 0 ? Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix()
                   : Eigen::Matrix3d::Identity();
  return Rigid3d(rotation * T.rotation, rotation * T.translation + delta.head<3>());
}

TEST(PlatePose, JacobianMatchesCentralDifferences) {
  const Cell cell = MakeCell();
  const Rigid3d T_s_w = cell.simulation.captures[0].T_s_w;
  const std::vector<double>& intrinsics = cell.simulation.truth.intrinsics;
  for (int id : {0, 100, 400}) {
    const Eigen::Vector3d p_w = cell.scenario.control_points[id].p_w;
    Eigen::Vector2d pixel;
    Eigen::Matrix<double, 2, 6> jacobian;
    ASSERT_TRUE(ProjectWithPoseJacobian(*cell.sensor, intrinsics, T_s_w, p_w, &pixel, &jacobian));
    for (int k = 0; k < 6; ++k) {
      const double h = k < 3 ? 1e-6 : 1e-7;
      Eigen::Matrix<double, 6, 1> delta = Eigen::Matrix<double, 6, 1>::Zero();
      delta(k) = h;
      Eigen::Vector2d plus, minus;
      Eigen::Matrix<double, 2, 6> unused;
      ASSERT_TRUE(ProjectWithPoseJacobian(*cell.sensor, intrinsics, Perturb(T_s_w, delta), p_w,
                                          &plus, &unused));
      ASSERT_TRUE(ProjectWithPoseJacobian(*cell.sensor, intrinsics, Perturb(T_s_w, -delta), p_w,
                                          &minus, &unused));
      const Eigen::Vector2d numeric = (plus - minus) / (2 * h);
      EXPECT_LT((numeric - jacobian.col(k)).norm(), 1e-6 * (1.0 + jacobian.col(k).norm()))
          << "point " << id << " column " << k;
    }
  }
}

TEST(PlatePose, RecoversTheExactPoseFromNoiseFreePoints) {
  const Cell cell = MakeCell();
  for (const SimulatedCapture& capture : cell.simulation.captures) {
    const std::vector<ImagePoint> points = ProjectVisiblePoints(
        *cell.sensor, cell.simulation.truth.intrinsics, capture.T_s_w,
        cell.scenario.control_points, 0.0, nullptr);
    const Rigid3d T_s_w = EstimatePlatePose(*cell.sensor, cell.simulation.truth.intrinsics, points,
                                            cell.scenario.control_points)
                              .value();
    EXPECT_LT((T_s_w.translation - capture.T_s_w.translation).norm(), 1e-12);
    EXPECT_LT(RotationAngleBetween(T_s_w.rotation, capture.T_s_w.rotation), 1e-12);
  }
  EXPECT_FALSE(EstimatePlatePose(*cell.sensor, cell.simulation.truth.intrinsics, {},
                                 cell.scenario.control_points)
                   .ok());
}

TEST(Evaluation, ReferencePoseLooksAtThePlateCentreFromDistanceD) {
  const Cell cell = MakeCell();
  const Rigid3d T_s2_w = ReferencePose(cell.scenario.control_points, 0.5);
  const Eigen::Vector3d centre_s = T_s2_w * PlateCentre(cell.scenario.control_points);
  EXPECT_NEAR(centre_s.x(), 0.0, 1e-15);
  EXPECT_NEAR(centre_s.y(), 0.0, 1e-15);
  EXPECT_NEAR(centre_s.z(), 0.5, 1e-15);
  EXPECT_TRUE(T_s2_w.rotation.isIdentity());
}

TEST(Evaluation, TheTrueModelScoresZero) {
  const Cell cell = MakeCell();
  const SystemState& truth = cell.simulation.truth;
  const EvaluationOptions options = Options(cell.scenario, 3);
  const std::vector<Rigid3d> poses =
      DrawEvaluationPoses(truth, *cell.sensor, cell.scenario.control_points, options).value();
  ASSERT_EQ(poses.size(), 3u);
  const ModelEvaluation evaluation =
      EvaluateModel("truth", truth, truth, *cell.sensor, cell.scenario.control_points, poses,
                    options)
          .value();
  ASSERT_EQ(evaluation.poses.size(), 3u);
  EXPECT_LT(evaluation.mean_E_RMS_px, 1e-9);
  EXPECT_LT(evaluation.mean_E_T_m, 1e-12);
  EXPECT_LT(evaluation.mean_E_R_rad, 1e-12);
  for (const PoseEvaluation& pose : evaluation.poses) EXPECT_GT(pose.num_points, 100);
}

// A wrong hand-eye pose makes the robot miss the reference pose: a
// translation error moves the camera (E_T, E_RMS) but keeps its orientation
// (E_R = 0); a rotation error shows in E_R.
TEST(Evaluation, HandEyeErrorsShowInTheMetrics) {
  const Cell cell = MakeCell();
  const SystemState& truth = cell.simulation.truth;
  const EvaluationOptions options = Options(cell.scenario, 3);
  const std::vector<Rigid3d> poses =
      DrawEvaluationPoses(truth, *cell.sensor, cell.scenario.control_points, options).value();
  for (const int component : {static_cast<int>(kPoseTx), static_cast<int>(kPoseAlpha)}) {
    SystemState model = truth;
    model.hand_eye(component) += 1e-3;  // 1 mm or 1 mrad
    const ModelEvaluation evaluation =
        EvaluateModel("shifted", truth, model, *cell.sensor, cell.scenario.control_points, poses,
                      options)
            .value();
    ASSERT_EQ(evaluation.poses.size(), 3u);
    std::printf("[ result   ] hand_eye(%d) + 1e-3: E_RMS %.3f px, E_T %.4f mm, E_R %.4f deg\n",
                component, evaluation.mean_E_RMS_px, evaluation.mean_E_T_m * 1e3,
                evaluation.mean_E_R_rad * 180 / M_PI);
    EXPECT_GT(evaluation.mean_E_RMS_px, 0.1);
    EXPECT_GT(evaluation.mean_E_T_m, 1e-4);
    EXPECT_LT(evaluation.mean_E_T_m, 5e-3);
    if (component == kPoseTx) {
      EXPECT_LT(evaluation.mean_E_R_rad, 1e-9);
    } else {
      EXPECT_GT(evaluation.mean_E_R_rad, 1e-4);
      EXPECT_LT(evaluation.mean_E_R_rad, 1e-2);
    }
  }
}

// The per-step functions of the real-robot flow (StartJoints,
// ReferenceJoints, ScoreReferenceImage, AverageEvaluation), chained by hand
// with the truth taking the images, give EvaluateModel's numbers exactly:
// the simulated and the real path share the same maths.
TEST(Evaluation, StepFunctionsReproduceEvaluateModel) {
  const Cell cell = MakeCell();
  const SystemState& truth = cell.simulation.truth;
  const std::vector<ControlPoint>& points = cell.scenario.control_points;
  const EvaluationOptions options = Options(cell.scenario, 3);
  const std::vector<Rigid3d> poses =
      DrawEvaluationPoses(truth, *cell.sensor, points, options).value();
  SystemState model = truth;
  model.hand_eye(kPoseTy) += 2e-3;
  model.offsets[1] += 1e-3;  // joint1.d
  const ModelEvaluation reference =
      EvaluateModel("model", truth, model, *cell.sensor, points, poses, options).value();
  ASSERT_EQ(reference.poses.size(), 3u);

  const Rigid3d T_s2_w = ReferencePose(points, options.distance, options.sampling.printed_side);
  const std::vector<ImagePoint> projected = ReferenceProjection(*cell.sensor, model, points, T_s2_w);
  const auto true_image = [&](const std::vector<double>& q) {
    const Rigid3d T_s_w = SensorFromWorld(truth.T_s_t(), truth.T_b_t(q), truth.T_b_w(0));
    return ProjectVisiblePoints(*cell.sensor, truth.intrinsics, T_s_w, points, 0.0, nullptr);
  };
  ModelEvaluation chained;
  chained.model = "model";
  for (int j = 0; j < 3; ++j) {
    const std::vector<double> q1 = StartJoints(model, poses[j], options.seed, j).value();
    const std::vector<double> q2 =
        ReferenceJoints(model, *cell.sensor, points, q1, true_image(q1), T_s2_w).value();
    PoseEvaluation pose =
        ScoreReferenceImage(model, *cell.sensor, points, projected, T_s2_w, true_image(q2)).value();
    EXPECT_EQ(q1, reference.poses[j].joints_start);
    EXPECT_EQ(q2, reference.poses[j].joints_reference);
    EXPECT_EQ(pose.E_RMS_px, reference.poses[j].E_RMS_px) << "pose " << j;
    EXPECT_EQ(pose.E_T_m, reference.poses[j].E_T_m);
    EXPECT_EQ(pose.E_R_rad, reference.poses[j].E_R_rad);
    EXPECT_EQ(pose.num_points, reference.poses[j].num_points);
    chained.poses.push_back(pose);
  }
  ASSERT_TRUE(AverageEvaluation(&chained).ok());
  std::printf("[ result   ] chained E_RMS %.6f px, EvaluateModel %.6f px\n", chained.mean_E_RMS_px,
              reference.mean_E_RMS_px);
  EXPECT_GT(chained.mean_E_RMS_px, 0.1);  // the model is wrong, the metric sees it
  EXPECT_EQ(chained.mean_E_RMS_px, reference.mean_E_RMS_px);

  ModelEvaluation empty;
  empty.model = "none";
  empty.notes.push_back("pose 1: IK failed");
  const Status failed = AverageEvaluation(&empty);
  ASSERT_FALSE(failed.ok());
  EXPECT_NE(failed.message().find("pose 1: IK failed"), std::string::npos) << failed.message();
}

// Eq. (41) over the ids common to both lists; none in common is an error.
TEST(Evaluation, ScoreReferenceImageUsesCommonIdsOnly) {
  const Cell cell = MakeCell();
  const SystemState& truth = cell.simulation.truth;
  const std::vector<ControlPoint>& points = cell.scenario.control_points;
  const Rigid3d T_s2_w = ReferencePose(points, 0.5);
  const std::vector<ImagePoint> projected = ReferenceProjection(*cell.sensor, truth, points, T_s2_w);
  ASSERT_GT(projected.size(), 10u);
  std::vector<ImagePoint> extracted;  // 10 marks spread over the view, shifted by 0.5 px
  for (size_t k = 0; k < 10; ++k) extracted.push_back(projected[k * (projected.size() / 10)]);
  for (ImagePoint& point : extracted) point.p_i.x() += 0.5;
  extracted.push_back({999999, Eigen::Vector2d(0.0, 0.0)});  // not in the reference view
  const PoseEvaluation pose =
      ScoreReferenceImage(truth, *cell.sensor, points, projected, T_s2_w, extracted).value();
  EXPECT_EQ(pose.num_points, 10);
  EXPECT_NEAR(pose.E_RMS_px, 0.5, 1e-12);
  const std::vector<ImagePoint> unrelated = {{999999, Eigen::Vector2d(1.0, 1.0)}};
  EXPECT_FALSE(
      ScoreReferenceImage(truth, *cell.sensor, points, projected, T_s2_w, unrelated).ok());
}

}  // namespace
}  // namespace robocal
