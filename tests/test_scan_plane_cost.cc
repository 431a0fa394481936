// The point-to-plane conditions of eq. (28): A (every block) and B = d d / d m
// against central differences, the plane transform against the point
// transform, and the corrections v of eqs. (38)-(39) against the condition.
#include "robocal/scan_plane_cost.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "robocal/surface_target_index.h"

#include "robocal/scan_correspondence.h"
#include "robocal/surface_index.h"
#include "support/gradient_check.h"
#include "support/synthetic_scan_scene.h"

namespace robocal {
namespace {

std::vector<double> PoseBlock(const Pose6d& pose) {
  return std::vector<double>(pose.data(), pose.data() + kPoseSize);
}

// Interior parameters away from their null value, so that d g / d i and
// d g / d m are not trivial.
std::vector<double> SomeDepthErrors() { return {2e-3, -1.5e-3}; }

void ExpectWithinCentralDifferences(const ScanPlaneCost& cost,
                                    const testing::ParameterBlocks& blocks) {
  const testing::GradientCheckResult check =
      testing::CheckCostFunctionJacobians(cost, blocks, testing::SlopeStep(1e-6, 1e-6));
  testing::GradientTolerance tolerance;
  tolerance.relative = 1e-6;
  tolerance.absolute = 1e-10;
  EXPECT_TRUE(check.Within(tolerance));
  std::printf("largest relative Jacobian error over %d conditions: %.2e\n", cost.num_residuals(),
              check.max_rel_error);
}

TEST(ScanPlaneCost, KinematicJacobianAMatchesCentralDifferences) {
  testing::ScanSceneOptions options;
  options.seed = 21;
  options.scans_per_station = 3;
  options.points_per_scan = 60;
  options.offset_factor = 3.0;
  options.noise_m = 0.5e-3;
  options.along_ray = true;
  const testing::ScanScene scene = testing::MakeScanScene(options);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> weight(0.5, 2.0);
  const SystemState& s = scene.truth;
  for (const ScanObservations& scan : scene.scans) {
    std::vector<double> sqrt_weights;
    for (size_t k = 0; k < scan.points_s.size(); ++k) sqrt_weights.push_back(weight(rng));
    const ScanPlaneCost cost(scene.sensor, &s.robot, *scan.joints,
                             PlanesOfFaces(scene.target->Faces()), scan.points_s, scan.faces,
                             sqrt_weights);
    ASSERT_EQ(cost.parameter_block_sizes().size(), 4u);
    ExpectWithinCentralDifferences(cost, {PoseBlock(s.hand_eye), PoseBlock(s.world_base[0]),
                                          s.offsets, SomeDepthErrors()});
  }
}

TEST(ScanPlaneCost, HandEyeOnlyJacobianAMatchesCentralDifferences) {
  testing::ScanSceneOptions options;
  options.seed = 22;
  options.scans_per_station = 2;
  options.points_per_scan = 50;
  options.hand_eye_only = true;
  const testing::ScanScene scene = testing::MakeScanScene(options);
  const SystemState& s = scene.truth;
  for (const ScanObservations& scan : scene.scans) {
    const ScanPlaneCost cost(scene.sensor, *scan.T_b_t, PlanesOfFaces(scene.target->Faces()),
                             scan.points_s, scan.faces,
                             std::vector<double>(scan.points_s.size(), 1.0));
    ASSERT_EQ(cost.parameter_block_sizes().size(), 3u);
    ExpectWithinCentralDifferences(cost,
                                   {PoseBlock(s.hand_eye), PoseBlock(s.world_base[0]), SomeDepthErrors()});
  }
}

// Test effects at the pose chain's two hooks: q_i' = q_i + g_i q_i^2 (joint
// space, one g per joint) and Delta'_c = Delta_c + (c + 1) t h (kinematic
// parameters, one h for all, t the capture time).
class SquaredJointEffect : public JointSpaceEffect {
 public:
  void Evaluate(const double* g, const EffectContext& context, double* delta,
                double* d_delta_d_g) const override {
    const int n = context.num_joints;
    for (int i = 0; i < n; ++i) {
      const double q = context.joints[i];
      delta[i] = g[i] * q * q;
      if (d_delta_d_g == nullptr) continue;
      for (int c = 0; c < n; ++c) d_delta_d_g[i * n + c] = c == i ? q * q : 0.0;
    }
  }
};
class LinearDriftEffect : public KinematicParameterEffect {
 public:
  void Evaluate(const double* h, const EffectContext& context, double* delta,
                double* d_delta_d_h) const override {
    const int m = kParametersPerJoint * context.num_joints;
    for (int c = 0; c < m; ++c) {
      delta[c] = (c + 1) * context.time_s * h[0];
      if (d_delta_d_h != nullptr) d_delta_d_h[c] = (c + 1) * context.time_s;
    }
  }
};

// Issue 22: the scan conditions take the pose chain's effect hooks (the
// chain of the reprojection cost): d_k at q', Delta', and d d_k / d p_e by
// the chain rule through the offset slots, against central differences; the
// effect moves the conditions.
TEST(ScanPlaneCost, ChainEffectJacobiansMatchCentralDifferences) {
  testing::ScanSceneOptions options;
  options.seed = 24;
  options.scans_per_station = 2;
  options.points_per_scan = 40;
  options.noise_m = 0.5e-3;
  const testing::ScanScene scene = testing::MakeScanScene(options);
  const SystemState& s = scene.truth;
  const SquaredJointEffect joint_effect;
  const LinearDriftEffect drift_effect;
  const int n = s.robot.NumJoints();
  std::vector<double> g(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) g[static_cast<size_t>(i)] = 1e-3 * (i + 1) * (i % 2 == 0 ? 1 : -1);
  const std::vector<double> h = {2e-5};
  for (size_t j = 0; j < scene.scans.size(); ++j) {
    const ScanObservations& scan = scene.scans[j];
    const std::vector<double> sqrt_weights(scan.points_s.size(), 1.0);
    ScanPlaneCost plain(scene.sensor, &s.robot, *scan.joints, PlanesOfFaces(scene.target->Faces()),
                        scan.points_s, scan.faces, sqrt_weights);
    ScanPlaneCost cost(scene.sensor, &s.robot, *scan.joints, PlanesOfFaces(scene.target->Faces()),
                       scan.points_s, scan.faces, sqrt_weights);
    cost.SetContext(scan.station, static_cast<int>(j), 3.0 + static_cast<double>(j));
    EffectHooks joint_hook;
    joint_hook.joint = &joint_effect;
    joint_hook.size = n;
    EffectHooks drift_hook;
    drift_hook.kinematic = &drift_effect;
    drift_hook.size = 1;
    cost.AddEffect(joint_hook);
    cost.AddEffect(drift_hook);
    ASSERT_EQ(cost.parameter_block_sizes().size(), 6u);
    ExpectWithinCentralDifferences(cost, {PoseBlock(s.hand_eye), PoseBlock(s.world_base[0]),
                                          s.offsets, SomeDepthErrors(), g, h});
    const std::vector<double> he = PoseBlock(s.hand_eye), wb = PoseBlock(s.world_base[0]);
    const std::vector<double> depth = SomeDepthErrors();
    const double* with[6] = {he.data(), wb.data(), s.offsets.data(), depth.data(), g.data(), h.data()};
    std::vector<double> with_effect(scan.points_s.size()), without(scan.points_s.size());
    ASSERT_TRUE(cost.Evaluate(with, with_effect.data(), nullptr));
    ASSERT_TRUE(plain.Evaluate(with, without.data(), nullptr));
    double largest_change = 0.0;
    for (size_t k = 0; k < with_effect.size(); ++k) {
      largest_change = std::max(largest_change, std::abs(with_effect[k] - without[k]));
    }
    EXPECT_GT(largest_change, 1e-4) << "the effects do not move the conditions";
  }
}

// B = d d / d m (eq. 33) against central differences of d in m, per point.
TEST(ScanPlaneCost, ObservationJacobianBMatchesCentralDifferences) {
  testing::ScanSceneOptions options;
  options.seed = 23;
  options.scans_per_station = 2;
  options.points_per_scan = 40;
  options.noise_m = 1e-3;
  const testing::ScanScene scene = testing::MakeScanScene(options);
  const SystemState& s = scene.truth;
  const std::vector<double> depth = SomeDepthErrors();
  const std::vector<double> he = PoseBlock(s.hand_eye), wb = PoseBlock(s.world_base[0]);
  for (const ScanObservations& scan : scene.scans) {
    for (size_t k = 0; k < scan.points_s.size(); ++k) {
      auto distance = [&](const Eigen::VectorXd& m, Eigen::VectorXd* value) {
        const ScanPlaneCost one(scene.sensor, &s.robot, *scan.joints,
                                PlanesOfFaces(scene.target->Faces()), {Eigen::Vector3d(m)},
                                {scan.faces[k]}, {1.0});
        const double* blocks[4] = {he.data(), wb.data(), s.offsets.data(), depth.data()};
        value->resize(1);
        (*value)(0) = one.Distance(blocks, 0, nullptr);
        return true;
      };
      const ScanPlaneCost one(scene.sensor, &s.robot, *scan.joints,
                              PlanesOfFaces(scene.target->Faces()), {scan.points_s[k]},
                              {scan.faces[k]}, {1.0});
      const double* blocks[4] = {he.data(), wb.data(), s.offsets.data(), depth.data()};
      Eigen::RowVector3d B;
      one.Distance(blocks, 0, &B);
      // ObservationJacobian gives the same B from the plane normal in s.
      const Eigen::Vector3d n_s = one.PlaneInSensor(one.SensorFromWorld(blocks), 0).normal_w;
      EXPECT_LT((ObservationJacobian(*scene.sensor, depth.data(), scan.points_s[k], n_s) - B).norm(),
                1e-15);
      const testing::GradientCheckResult check = testing::CheckJacobian(
          distance, scan.points_s[k], Eigen::MatrixXd(B), testing::ConstantStep(1e-4));
      testing::GradientTolerance tolerance;
      tolerance.relative = 1e-7;
      tolerance.absolute = 1e-11;
      ASSERT_TRUE(check.Within(tolerance)) << "point " << k;
    }
  }
}

// d = (G pi)^T p (plane into s) equals n_w . (T_w_s p_s) - o_w (point into w),
// and is 0 at the truth for noise-free points (sampled on the face planes).
TEST(ScanPlaneCost, DistanceIsZeroOnTheFacesAndAgreesWithThePointTransform) {
  testing::ScanSceneOptions options;
  options.seed = 24;
  options.scans_per_station = 2;
  options.points_per_scan = 100;
  const testing::ScanScene scene = testing::MakeScanScene(options);
  const SystemState& s = scene.truth;
  const std::vector<double> he = PoseBlock(s.hand_eye), wb = PoseBlock(s.world_base[0]);
  const std::vector<double> zero = {0.0, 0.0};
  for (const ScanObservations& scan : scene.scans) {
    const ScanPlaneCost cost(scene.sensor, &s.robot, *scan.joints,
                             PlanesOfFaces(scene.target->Faces()), scan.points_s, scan.faces,
                             std::vector<double>(scan.points_s.size(), 1.0));
    const double* blocks[4] = {he.data(), wb.data(), s.offsets.data(), zero.data()};
    std::vector<double> residuals(scan.points_s.size());
    ASSERT_TRUE(cost.Evaluate(blocks, residuals.data(), nullptr));
    const Rigid3d T_w_s = cost.SensorFromWorld(blocks).Inverse();
    for (size_t k = 0; k < residuals.size(); ++k) {
      EXPECT_LT(std::abs(residuals[k]), 1e-12);
      // Against a moved world-base pose: both forms agree.
      const SurfaceFace& face = scene.target->Faces()[static_cast<size_t>(scan.faces[k])];
      EXPECT_NEAR(cost.Distance(blocks, static_cast<int>(k), nullptr),
                  face.normal_w.dot(T_w_s * scan.points_s[k]) - face.offset_m, 1e-14);
    }
  }
}

TEST(ScanCorrespondence, ClosestPointOnTriangleCoversEveryRegion) {
  const Eigen::Vector3d a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  // Interior, the three vertex regions, the three edge regions.
  EXPECT_LT((ClosestPointOnTriangle({0.2, 0.3, 0.5}, a, b, c) - Eigen::Vector3d(0.2, 0.3, 0)).norm(), 1e-15);
  EXPECT_LT((ClosestPointOnTriangle({-1, -1, 1}, a, b, c) - a).norm(), 1e-15);
  EXPECT_LT((ClosestPointOnTriangle({2, -0.5, 0}, a, b, c) - b).norm(), 1e-15);
  EXPECT_LT((ClosestPointOnTriangle({-0.5, 2, 0}, a, b, c) - c).norm(), 1e-15);
  EXPECT_LT((ClosestPointOnTriangle({0.5, -1, 0}, a, b, c) - Eigen::Vector3d(0.5, 0, 0)).norm(), 1e-15);
  EXPECT_LT((ClosestPointOnTriangle({-1, 0.5, 0}, a, b, c) - Eigen::Vector3d(0, 0.5, 0)).norm(), 1e-15);
  EXPECT_LT((ClosestPointOnTriangle({1, 1, 0}, a, b, c) - Eigen::Vector3d(0.5, 0.5, 0)).norm(), 1e-15);
}

TEST(ScanCorrespondence, NearestFaceAssignmentFindsTheTrueFaceOfSurfacePoints) {
  testing::ScanSceneOptions options;
  options.seed = 25;
  options.scans_per_station = 2;
  options.points_per_scan = 300;
  const testing::ScanScene scene = testing::MakeScanScene(options);
  const FaceAssignment assign = NearestFaceAssignment(*scene.target, 0.01);
  int wrong = 0, total = 0;
  for (const ScanObservations& scan : scene.scans) {
    const Rigid3d T_w_s = scan.T_s_w->Inverse();
    for (size_t k = 0; k < scan.points_s.size(); ++k) {
      wrong += assign(T_w_s * scan.points_s[k]) != scan.faces[k];
      ++total;
    }
  }
  EXPECT_EQ(wrong, 0) << "of " << total;
  // A point 2 cm above the top face is near no face.
  EXPECT_EQ(assign(Eigen::Vector3d(0, 0, 0.02)), -1);
}

// The interior rule on the frustum wedge (frustum top 30 x 30 mm at z = 0,
// sides 0.75 mm outwards per mm down, tilted plane z = -24 mm + 0.16 x).
TEST(ScanCorrespondence, InteriorRuleLeavesOutPointsNearFaceEdges) {
  testing::ScanSceneOptions options;
  const testing::ScanScene scene = testing::MakeScanScene(options);
  const auto index = std::make_shared<const SurfaceIndex>(MakeSurfaceIndex(*scene.target));
  const FacePolygons polygons(*index);
  int top = -1;
  for (size_t f = 0; f < scene.target->Faces().size(); ++f) {
    if (scene.target->Faces()[f].name == "frustum_top") top = static_cast<int>(f);
  }
  ASSERT_GE(top, 0);
  // Depth of the projection inside the top square: 15 mm at its centre, 1 mm
  // next to the edge x = 15 mm, negative outside.
  EXPECT_NEAR(polygons.InteriorDepth(top, Eigen::Vector3d(0.0, 0.0, 3e-4)), 0.015, 1e-12);
  EXPECT_NEAR(polygons.InteriorDepth(top, Eigen::Vector3d(0.014, 0.0, -3e-4)), 0.001, 1e-12);
  EXPECT_NEAR(polygons.InteriorDepth(top, Eigen::Vector3d(0.017, 0.0, 0.0)), -0.002, 1e-12);
  // Largest |cot| of adjoining faces: the side -x against the tilted plane,
  // normals (-0.8, 0, 0.6) and (-0.16, 0, 1) / |.|: cos / sin = 0.728 / 0.704
  // (the top against a side: 0.75). Margin 3 x 0.5 mm x (1 + 1.034) = 3.05 mm.
  EXPECT_NEAR(polygons.LargestEdgeCotangent(), 0.728 / 0.704, 1e-9);
  EXPECT_NEAR(DefaultEdgeMargin(polygons, 0.5e-3, 3.0), 1.5e-3 * (1.0 + 0.728 / 0.704), 1e-12);

  const FaceAssignment interior = InteriorFaceAssignment(index, 0.01, 2.625e-3);
  const FaceAssignment nearest = InteriorFaceAssignment(index, 0.01, 0.0);
  EXPECT_EQ(interior(Eigen::Vector3d(0.0, 0.0, 3e-4)), top);
  EXPECT_EQ(interior(Eigen::Vector3d(0.014, 0.0, -3e-4)), -1);  // 1 mm from the edge
  EXPECT_EQ(nearest(Eigen::Vector3d(0.014, 0.0, -3e-4)), top);
  // On the tilted plane's extension 2 mm beyond its edge x = 75 mm: the
  // nearest face is the tilted plane, but the point projects outside it.
  const Eigen::Vector3d beyond(0.077, 0.0, -0.024 + 0.16 * 0.077);
  EXPECT_GE(nearest(beyond), 0);
  EXPECT_EQ(interior(beyond), -1);
  EXPECT_LT(polygons.InteriorDepth(nearest(beyond), beyond), 0.0);
  // The scene's surface points: every one the interior rule keeps is on its
  // true face, and only those near an edge are left out.
  int kept = 0, wrong = 0, total = 0;
  for (const ScanObservations& scan : scene.scans) {
    const Rigid3d T_w_s = scan.T_s_w->Inverse();
    for (size_t k = 0; k < scan.points_s.size(); ++k) {
      const Eigen::Vector3d p_w = T_w_s * scan.points_s[k];
      const int face = interior(p_w);
      ++total;
      if (face < 0) {
        EXPECT_LT(polygons.InteriorDepth(scan.faces[k], p_w), 2.625e-3 + 1e-12);
        continue;
      }
      ++kept;
      wrong += face != scan.faces[k] ? 1 : 0;
    }
  }
  EXPECT_EQ(wrong, 0);
  EXPECT_GT(kept, total / 2);
}

}  // namespace
}  // namespace robocal
