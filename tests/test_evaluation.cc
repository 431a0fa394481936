// Evaluation metrics (paper Section 7.1) and the pose estimation they use.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "robocal/evaluation.h"
#include "robocal/plate_pose.h"
#include "robocal/simulator.h"

namespace robocal {
namespace {

struct Cell {
  Scenario scenario;
  Simulation simulation;
  std::unique_ptr<SensorModel> sensor;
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

}  // namespace
}  // namespace robocal
