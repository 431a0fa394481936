// A model extension added by this file alone: a gear-ratio (scale) error per
// joint, registered as a parameter-block kind with a joint-space hook, then
// estimated by the unchanged Calibrate() with sigma and Gruen's T
// (parameter_blocks.h "Adding a block kind"). Also checks the Jacobians of
// the three hooks against central differences, and the columns that
// Linearize() returns for parameters outside the model.
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "support/synthetic_scene.h"
#include "robocal/adjustment_problem.h"
#include "robocal/calibration.h"
#include "robocal/parameter_blocks.h"
#include "robocal/reprojection_cost.h"
#include "robocal/result_io.h"
#include "support/gradient_check.h"

namespace robocal {
namespace {

// test_joint_scale.s<i>: q_i -> q_i + s_i q_i (a gear-ratio error of joint i).
//   delta_i = s_i q_i,   d delta_i / d s_j = q_i [i == j].
class JointScaleEffect : public JointSpaceEffect {
 public:
  void Evaluate(const double* s, const EffectContext& context, double* delta,
                double* d_delta_d_s) const override {
    const int n = context.num_joints;
    for (int i = 0; i < n; ++i) {
      delta[i] = s[i] * context.joints[i];
      if (d_delta_d_s == nullptr) continue;
      for (int j = 0; j < n; ++j) d_delta_d_s[i * n + j] = i == j ? context.joints[i] : 0.0;
    }
  }
};

class JointScaleKind : public ExtensionBlockKind {
 public:
  std::string Name() const override { return "test_joint_scale"; }
  std::string Description() const override { return "gear-ratio error per joint (test only)"; }
  std::string NamePattern() const override { return "test_joint_scale.s<i>"; }
  std::vector<BlockParameterInfo> Layout(const SystemState& state) const override {
    std::vector<BlockParameterInfo> layout;
    for (int i = 1; i <= state.robot.NumJoints(); ++i) {
      layout.push_back({"s" + std::to_string(i), "1", -0.01, 0.01});
    }
    return layout;
  }
  const JointSpaceEffect* JointEffect() const override { return &effect_; }

 private:
  JointScaleEffect effect_;
};
ROBOCAL_REGISTER_PARAMETER_BLOCK_KIND(JointScaleKind);

// test_pixel_shift.u|v: l -> pi + (u, v) + 1e-4 * (u * x, v * y) (target of a
// hook Jacobian check only).
class PixelShiftEffect : public PixelSpaceEffect {
 public:
  void Evaluate(const double* p, const Eigen::Vector2d& pixel, const EffectContext&,
                Eigen::Vector2d* delta, Eigen::Matrix<double, 2, Eigen::Dynamic>* d_delta_d_p,
                Eigen::Matrix2d* d_delta_d_pixel) const override {
    *delta = Eigen::Vector2d(p[0] * (1.0 + 1e-4 * pixel.x()), p[1] * (1.0 + 1e-4 * pixel.y()));
    if (d_delta_d_p != nullptr) {
      *d_delta_d_p = Eigen::Matrix2d::Zero();
      (*d_delta_d_p)(0, 0) = 1.0 + 1e-4 * pixel.x();
      (*d_delta_d_p)(1, 1) = 1.0 + 1e-4 * pixel.y();
    }
    if (d_delta_d_pixel != nullptr) {
      *d_delta_d_pixel = Eigen::Vector2d(1e-4 * p[0], 1e-4 * p[1]).asDiagonal();
    }
  }
};
class PixelShiftKind : public ExtensionBlockKind {
 public:
  std::string Name() const override { return "test_pixel_shift"; }
  std::string Description() const override { return "pixel shift (test only)"; }
  std::vector<BlockParameterInfo> Layout(const SystemState&) const override {
    return {{"u", "px"}, {"v", "px"}};
  }
  const PixelSpaceEffect* PixelEffect() const override { return &effect_; }

 private:
  PixelShiftEffect effect_;
};
ROBOCAL_REGISTER_PARAMETER_BLOCK_KIND(PixelShiftKind);

// test_target_bow.b: p_w -> p_w + (0, 0, b (x^2 + y^2)) (a bent plate).
class TargetBowEffect : public TargetSpaceEffect {
 public:
  void Evaluate(const double* p, const Eigen::Vector3d& p_w, const EffectContext&,
                Eigen::Vector3d* delta,
                Eigen::Matrix<double, 3, Eigen::Dynamic>* d_delta_d_p) const override {
    const double r2 = p_w.x() * p_w.x() + p_w.y() * p_w.y();
    *delta = Eigen::Vector3d(0.0, 0.0, p[0] * r2);
    if (d_delta_d_p != nullptr) *d_delta_d_p = Eigen::Vector3d(0.0, 0.0, r2);
  }
};
class TargetBowKind : public ExtensionBlockKind {
 public:
  std::string Name() const override { return "test_target_bow"; }
  std::string Description() const override { return "plate bow (test only)"; }
  std::vector<BlockParameterInfo> Layout(const SystemState&) const override {
    return {{"b", "m^-1"}};
  }
  const TargetSpaceEffect* TargetEffect() const override { return &effect_; }

 private:
  TargetBowEffect effect_;
};
ROBOCAL_REGISTER_PARAMETER_BLOCK_KIND(TargetBowKind);

const double kTrueScale[6] = {0.0, 4e-3, -3e-3, 2e-3, 0.0, 0.0};
const char* const kEstimatedScales[] = {"test_joint_scale.s2", "test_joint_scale.s3",
                                        "test_joint_scale.s4"};

// A scene whose joints have gear-ratio errors: the robot turns joint i by
// (1 + s_i) q_i when it reports q_i, so the reported readings are the true
// angles / (1 + s_i); the observed pixels stay those of the true angles.
testing::SyntheticScene ScaledJointScene(std::uint64_t seed, double noise_px) {
  testing::SceneOptions options;
  options.seed = seed;
  options.num_stations = 1;
  options.poses_per_station = 20;
  options.noise_px = noise_px;
  testing::SyntheticScene scene = testing::MakeSyntheticScene(options);
  for (CaptureObservations& capture : scene.captures) {
    for (size_t i = 0; i < capture.joints->size(); ++i) (*capture.joints)[i] /= 1.0 + kTrueScale[i];
  }
  return scene;
}

CalibrationProblemInput ScaleInput(const testing::SyntheticScene& scene, std::uint64_t seed,
                                   bool with_scale) {
  CalibrationProblemInput input;
  input.start = testing::PerturbedStart(scene, 0.005, 0.02, seed + 100);
  input.estimated = scene.estimated;
  if (with_scale) {
    EXPECT_TRUE(EnableExtensionBlock("test_joint_scale", &input.start).ok());
    for (const char* name : kEstimatedScales) input.estimated.push_back(name);
  }
  input.captures = scene.captures;
  input.control_points = scene.control_points;
  input.sensor = &scene.camera;
  return input;
}

const ParameterEstimate& Estimate(const CalibrationResult& result, const std::string& name) {
  for (const ParameterEstimate& p : result.parameters) {
    if (p.name == name) return p;
  }
  ADD_FAILURE() << "no parameter " << name;
  return result.parameters.front();
}

TEST(ExtensionBlock, TestOnlyJointScaleIsEstimatedWithSigmaAndT) {
  const testing::SyntheticScene scene = ScaledJointScene(5, 0.1);
  // Much of a scale error hides in the offsets Delta_theta; the rest stays
  // in the residuals until the block is added.
  const StatusOr<CalibrationResult> without = Calibrate(ScaleInput(scene, 5, false), {});
  const StatusOr<CalibrationResult> with = Calibrate(ScaleInput(scene, 5, true), {});
  ASSERT_TRUE(without.ok()) << without.message();
  ASSERT_TRUE(with.ok()) << with.message();
  std::printf("sigma0 without the scale block %.3f px, with it %.3f px (noise 0.1 px)\n",
              without->sigma0, with->sigma0);
  EXPECT_GT(without->sigma0, 2.0 * with->sigma0);
  EXPECT_NEAR(with->sigma0, 0.1, 0.02);
  EXPECT_EQ(with->num_unknowns, without->num_unknowns + 3);
  for (const char* name : kEstimatedScales) {
    const ParameterEstimate& s = Estimate(*with, name);
    const double truth = kTrueScale[name[std::string("test_joint_scale.s").size()] - '1'];
    std::printf("%s = %.6f +- %.6f (truth %.6f), T = %.1f\n", name, s.value, s.std, truth, s.T);
    EXPECT_TRUE(s.estimated);
    EXPECT_EQ(s.unit, "1");
    EXPECT_GT(s.std, 0.0);
    EXPECT_LT(std::abs(s.value - truth), 4.0 * s.std) << name;
    EXPECT_NEAR(s.T, s.value * s.value / (s.std * s.std), 1e-9 * s.T);
    EXPECT_TRUE(s.highly_significant) << name;
  }
  // Not estimated: present in the result, at its null value, without sigma.
  const ParameterEstimate& s1 = Estimate(*with, "test_joint_scale.s1");
  EXPECT_FALSE(s1.estimated);
  EXPECT_EQ(s1.value, 0.0);
  EXPECT_EQ(with->state.extensions.at("test_joint_scale").size(), 6u);
}

TEST(ExtensionBlock, ResultFileKeepsExtensionValues) {
  const testing::SyntheticScene scene = ScaledJointScene(6, 0.1);
  const StatusOr<CalibrationResult> result = Calibrate(ScaleInput(scene, 6, true), {});
  ASSERT_TRUE(result.ok()) << result.message();
  const std::string path = ::testing::TempDir() + "/extension_result.json";
  ASSERT_TRUE(WriteCalibrationResult(*result, "dataset.json", path).ok());
  const StatusOr<SystemState> state = ReadResultState(path);
  ASSERT_TRUE(state.ok()) << state.message();
  EXPECT_EQ(state->extensions, result->state.extensions);
  EXPECT_EQ(GetNamedValue("test_joint_scale.s2", *state).value(),
            Estimate(*result, "test_joint_scale.s2").value);
}

TEST(ExtensionBlock, JointScaleSigmaMatchesActualErrorsOverSeeds) {
  // RMS(error) / RMS(sigma) over seeds, per estimated scale: the reported
  // standard deviations describe the actual errors.
  constexpr int kSeeds = 16;
  double squared_error[3] = {0, 0, 0}, squared_sigma[3] = {0, 0, 0};
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const testing::SyntheticScene scene = ScaledJointScene(200 + seed, 0.5);
    const StatusOr<CalibrationResult> result = Calibrate(ScaleInput(scene, 200 + seed, true), {});
    ASSERT_TRUE(result.ok()) << "seed " << 200 + seed << ": " << result.message();
    for (int k = 0; k < 3; ++k) {
      const ParameterEstimate& s = Estimate(*result, kEstimatedScales[k]);
      const double error = s.value - kTrueScale[k + 1];
      squared_error[k] += error * error;
      squared_sigma[k] += s.std * s.std;
    }
  }
  for (int k = 0; k < 3; ++k) {
    const double ratio = std::sqrt(squared_error[k] / squared_sigma[k]);
    std::printf("%s: RMS error / RMS sigma = %.2f over %d seeds (201..%d)\n", kEstimatedScales[k],
                ratio, kSeeds, 200 + kSeeds);
    // For 16 seeds the ratio has a spread of about 1/sqrt(32) = 0.18.
    EXPECT_GT(ratio, 0.55) << kEstimatedScales[k];
    EXPECT_LT(ratio, 1.55) << kEstimatedScales[k];
  }
}

TEST(ExtensionBlock, HookJacobiansMatchCentralDifferences) {
  testing::SyntheticScene scene = ScaledJointScene(9, 0.0);
  const SystemState& truth = scene.truth;
  const CaptureObservations& capture = scene.captures[3];
  std::map<int, Eigen::Vector3d> p_w;
  for (const ControlPoint& point : scene.control_points) p_w[point.id] = point.p_w;
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector2d> observed;
  for (const ImagePoint& point : capture.points) {
    points.push_back(p_w.at(point.id));
    observed.push_back(point.p_i);
  }
  CaptureReprojectionCost cost(&scene.camera, &truth.robot, *capture.joints, points, observed,
                               std::vector<double>(points.size(), 1.0));
  const ParameterBlockRegistry& registry = ParameterBlockRegistry::Global();
  cost.AddEffect({registry.Find("test_joint_scale")->JointEffect(), nullptr, nullptr, 6});
  cost.AddEffect({nullptr, registry.Find("test_target_bow")->TargetEffect(), nullptr, 1});
  cost.AddEffect({nullptr, nullptr, registry.Find("test_pixel_shift")->PixelEffect(), 2});
  std::vector<std::vector<double>> blocks = {
      {truth.hand_eye.data(), truth.hand_eye.data() + 6},
      {truth.world_base[0].data(), truth.world_base[0].data() + 6},
      truth.offsets,
      truth.intrinsics,
      {1e-3, -2e-3, 5e-4, 0.0, 1e-3, 0.0},
      {0.05},
      {0.3, -0.2}};
  // Steps that change the largest pixel by about 1e-3 px (the intrinsics
  // span 1e-6 for sx in m/px to 1e3 for kappa).
  const testing::GradientCheckResult check = testing::CheckCostFunctionJacobians(cost, blocks);
  testing::GradientTolerance tolerance;
  tolerance.relative = 2e-5;
  tolerance.roundoff = 1e-12;  // pixels of ~1e3 carry ~1e-13 of rounding
  EXPECT_TRUE(check.Within(tolerance));
  EXPECT_EQ(check.columns.size(), 6u + 6 + 30 + 6 + 6 + 1 + 2);
}

TEST(ExtensionBlock, LinearizeGivesColumnsOutsideTheModel) {
  // At one point x, the columns of a parameter that is held fixed (returned
  // as A_o) equal its columns when it is estimated (in A_x).
  const testing::SyntheticScene scene = ScaledJointScene(11, 0.2);
  CalibrationProblemInput input = ScaleInput(scene, 11, true);
  SystemState state_fixed = input.start, state_free = input.start;
  AdjustmentProblem fixed(&state_fixed), free(&state_free);
  std::vector<std::string> model = scene.estimated;
  std::vector<std::string> notes;
  ASSERT_TRUE(fixed.SetEstimated(model).ok());
  model.insert(model.end(), std::begin(kEstimatedScales), std::end(kEstimatedScales));
  ASSERT_TRUE(free.SetEstimated(model).ok());
  ASSERT_TRUE(AddReprojectionTerms(input, &fixed, &notes).ok());
  ASSERT_TRUE(AddReprojectionTerms(input, &free, &notes).ok());
  ASSERT_TRUE(fixed.Finalize().ok());
  ASSERT_TRUE(free.Finalize().ok());
  const Linearization outside = fixed.Linearize(2, true);
  const Linearization inside = free.Linearize(1, false);
  EXPECT_NEAR(outside.weighted_square_sum, inside.weighted_square_sum,
              1e-12 * inside.weighted_square_sum);
  const int n_x = fixed.NumUnknowns();
  ASSERT_EQ(free.NumUnknowns(), n_x + 3);
  for (int k = 0; k < 3; ++k) {
    const int canonical = fixed.ParameterIndex(kEstimatedScales[k]);
    const auto at = std::find(outside.other.begin(), outside.other.end(), canonical);
    ASSERT_NE(at, outside.other.end());
    const int o = static_cast<int>(at - outside.other.begin());
    const int x = free.FreeIndex()[static_cast<size_t>(free.ParameterIndex(kEstimatedScales[k]))];
    EXPECT_NEAR(outside.g_o(o), inside.g(x), 1e-9 * std::abs(inside.g(x)));
    EXPECT_NEAR(outside.N_oo(o, o), inside.N(x, x), 1e-9 * inside.N(x, x));
    for (int c = 0; c < n_x; ++c) {
      EXPECT_NEAR(outside.N_xo(c, o), inside.N(c, x), 1e-9 * std::sqrt(inside.N(c, c) * inside.N(x, x)));
    }
  }
  // The parameters that are estimated in both share N.
  EXPECT_LT((outside.N - inside.N.topLeftCorner(n_x, n_x)).norm(), 1e-9 * inside.N.norm());
}

TEST(ExtensionBlock, ExtensionWithoutHookCannotBeEstimatedAndHandEyeOnlyRefusesJointHooks) {
  testing::SceneOptions options;
  options.hand_eye_only = true;
  options.poses_per_station = 8;
  const testing::SyntheticScene scene = testing::MakeSyntheticScene(options);
  CalibrationProblemInput input;
  input.start = testing::PerturbedStart(scene, 0.005, 0.02, 3);
  ASSERT_TRUE(EnableExtensionBlock("test_joint_scale", &input.start).ok());
  input.estimated = scene.estimated;
  input.captures = scene.captures;
  input.control_points = scene.control_points;
  input.sensor = &scene.camera;
  const StatusOr<CalibrationResult> result = Calibrate(input, {});
  ASSERT_FALSE(result.ok());
  EXPECT_NE(result.message().find("test_joint_scale"), std::string::npos) << result.message();
  EXPECT_NE(result.message().find("flange poses"), std::string::npos) << result.message();
}

}  // namespace
}  // namespace robocal
