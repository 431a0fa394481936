#include "robocal/reprojection_cost.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "support/synthetic_scene.h"
#include "robocal/kinematics.h"
#include "robocal/plugin_context.h"
#include "support/gradient_check.h"

namespace robocal {
namespace {

// Checks every block of a capture cost against central differences
// (support/gradient_check.h): per column, |J_analytic - J_numeric| <=
// 1e-6 |J_numeric| + 1e-9, norms over all residual rows. Steps change the
// largest residual by about 1e-3 px: small against the curvature, large
// against rounding (~1e-13 px).
void ExpectJacobianMatchesCentralDifferences(const CaptureReprojectionCost& cost,
                                             const std::vector<std::vector<double>>& blocks) {
  const testing::GradientCheckResult check =
      testing::CheckCostFunctionJacobians(cost, blocks, testing::SlopeStep(1e-3, 1e-6));
  testing::GradientTolerance tolerance;
  tolerance.relative = 1e-6;
  tolerance.absolute = 1e-9;
  EXPECT_TRUE(check.Within(tolerance));
  std::printf("largest relative Jacobian error over %d rows: %.2e\n", cost.num_residuals(),
              check.max_rel_error);
}

std::vector<Eigen::Vector3d> PointsOf(const testing::SyntheticScene& scene,
                                      const CaptureObservations& capture) {
  std::vector<Eigen::Vector3d> points;
  for (const ImagePoint& p : capture.points) points.push_back(scene.control_points[p.id].p_w);
  return points;
}
std::vector<Eigen::Vector2d> PixelsOf(const CaptureObservations& capture) {
  std::vector<Eigen::Vector2d> pixels;
  for (const ImagePoint& p : capture.points) pixels.push_back(p.p_i);
  return pixels;
}

TEST(ReprojectionCost, KinematicJacobianMatchesCentralDifferences) {
  testing::SceneOptions options;
  options.seed = 11;
  options.poses_per_station = 4;
  options.offset_factor = 3.0;
  const testing::SyntheticScene scene = testing::MakeSyntheticScene(options);
  ASSERT_EQ(scene.captures.size(), 4u);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> weight(0.5, 2.0);
  for (const CaptureObservations& capture : scene.captures) {
    std::vector<double> sqrt_weights;
    for (size_t k = 0; k < capture.points.size(); ++k) sqrt_weights.push_back(weight(rng));
    const CaptureReprojectionCost cost(&scene.camera, &scene.truth.robot, *capture.joints,
                                       PointsOf(scene, capture), PixelsOf(capture), sqrt_weights);
    ASSERT_EQ(cost.parameter_block_sizes().size(), 4u);
    const SystemState& s = scene.truth;
    ExpectJacobianMatchesCentralDifferences(
        cost, {std::vector<double>(s.hand_eye.data(), s.hand_eye.data() + 6),
               std::vector<double>(s.world_base[0].data(), s.world_base[0].data() + 6), s.offsets,
               s.intrinsics});
  }
}

TEST(ReprojectionCost, HandEyeOnlyJacobianMatchesCentralDifferences) {
  testing::SceneOptions options;
  options.seed = 12;
  options.poses_per_station = 3;
  options.hand_eye_only = true;
  const testing::SyntheticScene scene = testing::MakeSyntheticScene(options);
  for (const CaptureObservations& capture : scene.captures) {
    const CaptureReprojectionCost cost(&scene.camera, *capture.T_b_t, PointsOf(scene, capture),
                                       PixelsOf(capture),
                                       std::vector<double>(capture.points.size(), 1.0));
    ASSERT_EQ(cost.parameter_block_sizes().size(), 3u);
    const SystemState& s = scene.truth;
    ExpectJacobianMatchesCentralDifferences(
        cost, {std::vector<double>(s.hand_eye.data(), s.hand_eye.data() + 6),
               std::vector<double>(s.world_base[0].data(), s.world_base[0].data() + 6),
               s.intrinsics});
  }
}

TEST(ReprojectionCost, ResidualIsWeightedReprojectionError) {
  testing::SceneOptions options;
  options.seed = 13;
  options.poses_per_station = 1;
  const testing::SyntheticScene scene = testing::MakeSyntheticScene(options);
  const CaptureObservations& capture = scene.captures.at(0);
  std::vector<Eigen::Vector2d> shifted = PixelsOf(capture);
  for (Eigen::Vector2d& p : shifted) p += Eigen::Vector2d(0.5, -0.25);
  const CaptureReprojectionCost cost(&scene.camera, &scene.truth.robot, *capture.joints,
                                     PointsOf(scene, capture), shifted,
                                     std::vector<double>(shifted.size(), 2.0));
  const SystemState& s = scene.truth;
  const double* blocks[4] = {s.hand_eye.data(), s.world_base[0].data(), s.offsets.data(),
                             s.intrinsics.data()};
  std::vector<double> residuals(cost.num_residuals());
  ASSERT_TRUE(cost.Evaluate(blocks, residuals.data(), nullptr));
  // True data, observations shifted by (0.5, -0.25) px, sqrt(w) = 2: r = 2 (f - l).
  for (int k = 0; k < cost.NumPoints(); ++k) {
    EXPECT_NEAR(residuals[2 * k], -1.0, 1e-9);
    EXPECT_NEAR(residuals[2 * k + 1], 0.5, 1e-9);
  }
}

// The same check through the real camera plugin (polynomial model, 10
// intrinsics): the plugin's analytic d pixel / d p_s and d pixel / d i chained
// in the cost agree with central differences of the whole eq. (19).
// Evaluate() without Jacobians takes a double-only path (no Jets); it must give
// the same residuals as the Jet path, away from the truth too.
TEST(ReprojectionCost, ResidualOnlyPathMatchesJacobianPath) {
  testing::SceneOptions options;
  options.seed = 17;
  options.poses_per_station = 1;
  const testing::SyntheticScene scene = testing::MakeSyntheticScene(options);
  const CaptureObservations& capture = scene.captures.at(0);
  const CaptureReprojectionCost cost(&scene.camera, &scene.truth.robot, *capture.joints,
                                     PointsOf(scene, capture), PixelsOf(capture),
                                     std::vector<double>(capture.points.size(), 1.0));
  SystemState s = scene.truth;
  s.hand_eye(3) += 0.01;
  s.world_base[0](0) -= 0.002;
  for (size_t k = 0; k < s.offsets.size(); ++k) s.offsets[k] += 1e-4 * static_cast<double>(k % 3);
  const double* blocks[4] = {s.hand_eye.data(), s.world_base[0].data(), s.offsets.data(),
                             s.intrinsics.data()};
  const int rows = cost.num_residuals();
  std::vector<double> plain(rows), with_jacobians(rows);
  std::vector<std::vector<double>> jacobians;
  std::vector<double*> jacobian_pointers;
  for (int32_t size : cost.parameter_block_sizes()) jacobians.emplace_back(rows * size);
  for (std::vector<double>& jacobian : jacobians) jacobian_pointers.push_back(jacobian.data());
  ASSERT_TRUE(cost.Evaluate(blocks, plain.data(), nullptr));
  ASSERT_TRUE(cost.Evaluate(blocks, with_jacobians.data(), jacobian_pointers.data()));
  double largest = 0.0, largest_difference = 0.0;
  for (int r = 0; r < rows; ++r) {
    largest = std::max(largest, std::abs(plain[r]));
    largest_difference = std::max(largest_difference, std::abs(plain[r] - with_jacobians[r]));
  }
  std::printf("residual-only vs Jet path: max |r| %.3g px, max difference %.3g px\n", largest,
              largest_difference);
  EXPECT_GT(largest, 1.0);  // the perturbation moved the points
  EXPECT_LT(largest_difference, 1e-9);
}

TEST(ReprojectionCost, PolynomialCameraPluginJacobianMatchesCentralDifferences) {
  StatusOr<std::unique_ptr<ProjectiveSensor>> sensor = GlobalPluginRegistry().CreateCamera(
      "camera", R"({"plugin": "camera", "distortion": "polynomial", "image_size_px": [1280, 1024]})");
  ASSERT_TRUE(sensor.ok()) << sensor.message();
  ASSERT_EQ((*sensor)->NumParameters(), 10);
  // c, K1, K2, K3, P1, P2, sx, sy, cx, cy (HALCON units).
  const std::vector<double> intrinsics = {8.4e-3, 800.0, -4e6, 1e11, 0.01, -0.02,
                                          5.21e-6, 5.2e-6, 645.0, 502.0};
  testing::SceneOptions options;
  options.seed = 14;
  options.poses_per_station = 2;
  const testing::SyntheticScene scene = testing::MakeSyntheticScene(options);
  const SystemState& s = scene.truth;
  for (const CaptureObservations& capture : scene.captures) {
    const CaptureReprojectionCost cost(sensor->get(), &s.robot, *capture.joints,
                                       PointsOf(scene, capture), PixelsOf(capture),
                                       std::vector<double>(capture.points.size(), 1.0));
    ExpectJacobianMatchesCentralDifferences(
        cost, {std::vector<double>(s.hand_eye.data(), s.hand_eye.data() + 6),
               std::vector<double>(s.world_base[0].data(), s.world_base[0].data() + 6), s.offsets,
               intrinsics});
  }
}

}  // namespace
}  // namespace robocal
