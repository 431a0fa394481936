// Discovery's residual diagnostics and image injection (docs/discovery.md):
// the periodogram's false-alarm rate over seeds and
// its power, the model-based diagnostics on data with and without a hidden
// elasticity, and the sensor / target / pose models that render injected
// effects into images.
#include <cmath>
#include <cstdio>
#include <map>
#include <random>

#include <gtest/gtest.h>

#include "robocal/calibration.h"
#include "robocal/discovery.h"
#include "robocal/effect_injection.h"
#include "robocal/effect_library.h"
#include "robocal/effect_rendering.h"
#include "robocal/kinematics.h"
#include "robocal/reprojection_cost.h"
#include "robocal/residual_diagnostics.h"
#include "support/discovery_baseline.h"
#include "support/gradient_check.h"
#include "support/synthetic_scene.h"

namespace robocal {
namespace {

const Eigen::Vector2d kCentre(640.0, 512.0);

using Baseline = testing::DiscoveryBaseline;  // tests/support/discovery_baseline.h

TEST(Periodogram, FalseAlarmRateOverSeedsIsAtMostItsLevel) {
  // No structure: y ~ N(0, 0.4^2) at uniform angles. Family-wise level 5 %
  // over k = 1..6: over 400 seeds, the count of families with a significant
  // line is binomial(400, <= 0.05): mean <= 20, P(count > 34) < 1e-3.
  int alarms = 0;
  constexpr int kSeeds = 400;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    std::mt19937_64 rng(static_cast<std::uint64_t>(seed));
    std::uniform_real_distribution<double> angle(-3.0, 3.0);
    std::normal_distribution<double> noise(0.0, 0.4);
    std::vector<double> q, y;
    for (int m = 0; m < 300; ++m) q.push_back(angle(rng)), y.push_back(noise(rng) + 0.1);
    const std::vector<PeriodogramLine> lines = AnglePeriodogram(q, y);
    ASSERT_EQ(lines.size(), 6u);
    bool any = false;
    for (const PeriodogramLine& line : lines) any |= line.significant;
    alarms += any ? 1 : 0;
  }
  std::printf("periodogram false alarms: %d of %d\n", alarms, kSeeds);
  EXPECT_LE(alarms, 34);
  EXPECT_GE(alarms, 5);  // the threshold is not absurdly conservative either
}

TEST(Periodogram, FindsTheFrequencyAndAmplitudeOfAPlantedSinusoid) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> angle(-3.0, 3.0);
  std::normal_distribution<double> noise(0.0, 0.4);
  std::vector<double> q, y;
  for (int m = 0; m < 2000; ++m) {
    q.push_back(angle(rng));
    y.push_back(0.15 * std::sin(2.0 * q.back() + 0.4) + noise(rng));
  }
  const std::vector<PeriodogramLine> lines = AnglePeriodogram(q, y);
  ASSERT_EQ(lines.size(), 6u);
  EXPECT_EQ(lines[1].k, 2);
  EXPECT_TRUE(lines[1].significant);
  EXPECT_NEAR(lines[1].amplitude_px, 0.15, 0.04);  // sd of A: 0.4 sqrt(2 / 2000) = 0.013
  EXPECT_GT(lines[1].amplitude_px, lines[1].threshold_px);
  for (const PeriodogramLine& line : lines) {
    if (line.k != 2) {
      EXPECT_LT(line.amplitude_px, 0.06) << "k = " << line.k;
    }
  }
}

// Bins of `diagnostic` whose 95 % band excludes 0.
int BinsAwayFromZero(const ResidualDiagnostic& diagnostic) {
  int away = 0;
  for (const DiagnosticBin& bin : diagnostic.bins) away += (bin.lower > 0.0 || bin.upper < 0.0) ? 1 : 0;
  return away;
}

const ResidualDiagnostic* Find(const std::vector<ResidualDiagnostic>& list, const std::string& name) {
  for (const ResidualDiagnostic& d : list) {
    if (d.variable == name) return &d;
  }
  return nullptr;
}

TEST(ResidualDiagnostics, GravityTorqueProfileShowsAHiddenElasticityAndNotNullData) {
  ASSERT_TRUE(RegisterEffectLibrary().ok());
  InjectedEffects effects;
  effects.parameters["joint_elastic.j2"] = 2e-4;
  const Baseline elastic = testing::FitDiscoveryBaseline(31, effects, 0.3, 24);
  const Baseline null = testing::FitDiscoveryBaseline(31, {}, 0.3, 24);
  const std::vector<ResidualDiagnostic> with = ResidualDiagnostics(elastic.input, elastic.result, kCentre);
  const std::vector<ResidualDiagnostic> without = ResidualDiagnostics(null.input, null.result, kCentre);
  for (const char* name : {"joint2_direction", "joint2_gravity_torque", "target_tilt",
                           "target_distance", "target_x", "target_y"}) {
    ASSERT_NE(Find(with, name), nullptr) << name;
    EXPECT_FALSE(Find(with, name)->bins.empty()) << name;
  }
  EXPECT_EQ(Find(with, "joint2_direction")->periodogram.size(), 6u);
  const int away_with = BinsAwayFromZero(*Find(with, "joint2_gravity_torque"));
  const int away_without = BinsAwayFromZero(*Find(without, "joint2_gravity_torque"));
  std::printf("joint2_gravity_torque bins away from 0: %d with elasticity, %d without\n", away_with,
              away_without);
  EXPECT_GE(away_with, 3);
  EXPECT_LE(away_without, 2);
  // The residuals at the solution equal the fit's own.
  const std::vector<ObservationResidual> again = ResidualsAt(elastic.input, elastic.result.state);
  ASSERT_EQ(again.size(), elastic.result.residuals.size());
  for (size_t k = 0; k < again.size(); k += 97) {
    EXPECT_NEAR(again[k].dx_px, elastic.result.residuals[k].dx_px, 1e-6);
    EXPECT_NEAR(again[k].dy_px, elastic.result.residuals[k].dy_px, 1e-6);
  }
}

TEST(EffectRendering, PixelSensorUnprojectInvertsProjectWithTheDisplacement) {
  ASSERT_TRUE(RegisterEffectLibrary().ok());
  testing::SceneOptions options;
  const testing::SyntheticScene scene = testing::MakeSyntheticScene(options);
  InjectedEffects effects;
  effects.parameters["camera_decentering.P1"] = 2e-4;
  effects.lens_bump_px = 1.5;
  effects.lens_bump_centre_px = kCentre + Eigen::Vector2d(100, -50);
  StatusOr<std::unique_ptr<InjectedImageModel>> model =
      InjectedImageModel::Make(effects, scene.truth, scene.camera, kCentre);
  ASSERT_TRUE(model.ok()) << model.message();
  const ProjectiveSensor& sensor = (*model)->Sensor();
  ASSERT_TRUE((*model)->HasPixelEffect());
  const double* intrinsics = scene.truth.intrinsics.data();
  double largest_shift = 0.0;
  for (double u = 20; u < 1280; u += 97) {
    for (double v = 20; v < 1024; v += 83) {
      Eigen::Vector3d ray;
      ASSERT_TRUE(sensor.Unproject(intrinsics, Eigen::Vector2d(u, v), &ray));
      Eigen::Vector2d pixel, plain;
      ASSERT_TRUE(sensor.Project(intrinsics, 0.7 * ray, &pixel, nullptr, nullptr));
      EXPECT_NEAR((pixel - Eigen::Vector2d(u, v)).norm(), 0.0, 1e-6);
      ASSERT_TRUE(scene.camera.Project(intrinsics, 0.7 * ray, &plain, nullptr, nullptr));
      largest_shift = std::max(largest_shift, (pixel - plain).norm());
    }
  }
  EXPECT_GT(largest_shift, 0.5);  // the effect is there: P1 2e-4 and the bump move points by ~0.95 px
}

TEST(EffectRendering, PoseOfAnInjectedJointEffectIsTheChainAtTheEffectiveJoints) {
  ASSERT_TRUE(RegisterEffectLibrary().ok());
  testing::SceneOptions options;
  const testing::SyntheticScene scene = testing::MakeSyntheticScene(options);
  const std::vector<double>& q = *scene.captures[1].joints;
  const Rigid3d truth = SensorFromWorld(RigidFromPose(scene.truth.hand_eye.data()),
                                        ForwardKinematics<double>(scene.truth.robot, q.data(),
                                                                  scene.truth.offsets.data()),
                                        RigidFromPose(scene.truth.world_base[0].data()));
  StatusOr<std::unique_ptr<InjectedImageModel>> none =
      InjectedImageModel::Make({}, scene.truth, scene.camera, kCentre);
  ASSERT_TRUE(none.ok());
  const StatusOr<Rigid3d> same = (*none)->SensorFromWorld(0, q, truth);
  ASSERT_TRUE(same.ok());
  EXPECT_LT((same->translation - truth.translation).norm(), 1e-10);
  InjectedEffects effects;
  effects.parameters["joint_elastic.j2"] = 2e-4;
  StatusOr<std::unique_ptr<InjectedImageModel>> elastic =
      InjectedImageModel::Make(effects, scene.truth, scene.camera, kCentre);
  ASSERT_TRUE(elastic.ok());
  std::vector<double> moved = q;
  moved[1] += 2e-4 * GravityTorqueProxy(scene.truth.robot, q.data(), 1);
  const Rigid3d expected = SensorFromWorld(RigidFromPose(scene.truth.hand_eye.data()),
                                           ForwardKinematics<double>(scene.truth.robot, moved.data(),
                                                                     scene.truth.offsets.data()),
                                           RigidFromPose(scene.truth.world_base[0].data()));
  const StatusOr<Rigid3d> pose = (*elastic)->SensorFromWorld(0, q, truth);
  ASSERT_TRUE(pose.ok());
  EXPECT_LT((pose->translation - expected.translation).norm(), 1e-10);
  EXPECT_GT((pose->translation - truth.translation).norm(), 1e-5);
  // Out of the plate's plane: refused with a message.
  InjectedEffects bow;
  bow.parameters["target_bow.b"] = 0.1;
  const auto refused = InjectedImageModel::Make(bow, scene.truth, scene.camera, kCentre);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.message().find("target_bow"), std::string::npos) << refused.message();
}

}  // namespace
}  // namespace robocal
