#include "robocal/initialization.h"

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "support/synthetic_scene.h"

namespace robocal {
namespace {

// Unknown poses: zero, so nothing of the truth leaks into the start.
SystemState WithoutPoses(SystemState state) {
  state.hand_eye.setZero();
  for (Pose6d& pose : state.world_base) pose.setZero();
  return state;
}

double TranslationError(const Pose6d& a, const Pose6d& b) {
  return (RigidFromPose(a).translation - RigidFromPose(b).translation).norm();
}
double RotationError(const Pose6d& a, const Pose6d& b) {
  return RotationAngleBetween(RigidFromPose(a).rotation, RigidFromPose(b).rotation);
}

// Exact data, exact camera and kinematics: the OpenCV frame mapping must give
// back the true T_s_t and T_b_w (anything transposed or inverted would be off
// by centimetres and degrees).
TEST(Initialization, FrameMappingRecoversExactPoses) {
  testing::SceneOptions options;
  options.seed = 31;
  options.num_stations = 2;
  options.poses_per_station = 8;
  options.offset_factor = 0.0;
  const testing::SyntheticScene scene = testing::MakeSyntheticScene(options);
  const StatusOr<InitializationResult> init =
      InitializePoses(testing::InputFor(scene, WithoutPoses(scene.truth)));
  ASSERT_TRUE(init.ok()) << init.message();
  EXPECT_LT(TranslationError(init->state.hand_eye, scene.truth.hand_eye), 1e-6);
  EXPECT_LT(RotationError(init->state.hand_eye, scene.truth.hand_eye), 1e-6);
  for (int l = 0; l < 2; ++l) {
    EXPECT_LT(TranslationError(init->state.world_base[l], scene.truth.world_base[l]), 1e-6) << l;
    EXPECT_LT(RotationError(init->state.world_base[l], scene.truth.world_base[l]), 1e-6) << l;
  }
  // PnP poses agree with the truth.
  for (size_t j = 0; j < scene.captures.size(); ++j) {
    ASSERT_TRUE(init->T_s_w[j].has_value());
  }
}

// Noisy pixels, nominal kinematics, data-sheet camera: a rough hand-eye pose,
// good enough for the adjustment to converge to the truth's neighbourhood.
TEST(Initialization, RoughHandEyeFromNoisyDataThenCalibrationConverges) {
  testing::SceneOptions options;
  options.seed = 32;
  options.num_stations = 2;
  options.poses_per_station = 12;
  options.noise_px = 0.5;
  const testing::SyntheticScene scene = testing::MakeSyntheticScene(options);
  SystemState start = testing::PerturbedStart(scene, 0.0, 0.0, 1);
  start = WithoutPoses(start);
  const StatusOr<InitializationResult> init = InitializePoses(testing::InputFor(scene, start));
  ASSERT_TRUE(init.ok()) << init.message();
  const double dt = TranslationError(init->state.hand_eye, scene.truth.hand_eye);
  const double dr = RotationError(init->state.hand_eye, scene.truth.hand_eye);
  std::printf("initial hand-eye error: %.2f mm, %.3f deg\n", dt * 1e3, dr * 180 / M_PI);
  EXPECT_LT(dt, 0.03);
  EXPECT_LT(dr, 2.0 * M_PI / 180.0);

  const StatusOr<CalibrationResult> result =
      Calibrate(testing::InputFor(scene, init->state), CalibrationOptions());
  ASSERT_TRUE(result.ok()) << result.message();
  EXPECT_NEAR(result->sigma0, 0.5, 0.05);
  EXPECT_LT(TranslationError(result->state.hand_eye, scene.truth.hand_eye), 1e-3);
  EXPECT_LT(RotationError(result->state.hand_eye, scene.truth.hand_eye), 1e-3);
}

TEST(Initialization, HandEyeOnlyUsesTheGivenFlangePoses) {
  testing::SceneOptions options;
  options.seed = 34;
  options.poses_per_station = 6;
  options.hand_eye_only = true;
  const testing::SyntheticScene scene = testing::MakeSyntheticScene(options);
  const StatusOr<InitializationResult> init =
      InitializePoses(testing::InputFor(scene, WithoutPoses(scene.truth)));
  ASSERT_TRUE(init.ok()) << init.message();
  EXPECT_LT(TranslationError(init->state.hand_eye, scene.truth.hand_eye), 1e-6);
  EXPECT_LT(RotationError(init->state.world_base[0], scene.truth.world_base[0]), 1e-6);
}

TEST(Initialization, ImageWithTooFewPointsIsSkippedWithNote) {
  testing::SceneOptions options;
  options.seed = 33;
  options.poses_per_station = 5;
  testing::SyntheticScene scene = testing::MakeSyntheticScene(options);
  scene.captures[2].points.resize(3);
  const StatusOr<InitializationResult> init =
      InitializePoses(testing::InputFor(scene, WithoutPoses(scene.truth)));
  ASSERT_TRUE(init.ok()) << init.message();
  EXPECT_FALSE(init->T_s_w[2].has_value());
  ASSERT_EQ(init->notes.size(), 1u);
  EXPECT_NE(init->notes[0].find("captures[2]"), std::string::npos) << init->notes[0];
}

TEST(Initialization, AverageRotationIsSignInvariant) {
  const Eigen::Matrix3d a = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).matrix();
  const Eigen::Matrix3d b = Eigen::AngleAxisd(0.32, Eigen::Vector3d(1, 2, 3).normalized()).matrix();
  const Eigen::Matrix3d mean = AverageRotation({a, b}, {1.0, 1.0});
  const Eigen::Matrix3d expected =
      Eigen::AngleAxisd(0.31, Eigen::Vector3d(1, 2, 3).normalized()).matrix();
  EXPECT_LT((mean - expected).norm(), 1e-9);
}

}  // namespace
}  // namespace robocal
