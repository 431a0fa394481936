// The stopping rule in units of sigma (AdjustmentOptions::sigma_step_tolerance,
// docs/adjustment.md "Convergence") and the report of parameters the data do
// not determine (issue 11 item 3).
//
// Scene: a low-distortion 640 x 480 camera (f = 550 px, the camera plugin's
// polynomial model) on 13 views of a 10 x 10 circle grid (25 mm pitch) in
// hand-eye-only mode, the layout of the public ROS-Industrial data set. K2
// and K3 of such a lens are not determined: with Ceres' tolerances alone the
// adjustment creeps along them for 100 iterations; the sigma rule stops it.
// Seeds are fixed and printed.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "plugin_test_util.h"
#include "robocal/calibration.h"
#include "robocal/system_state.h"
#include "support/synthetic_scene.h"

namespace robocal {
namespace {

constexpr double kDeg = M_PI / 180.0;

// T_w_s of a camera at c_w looking at target_w, rolled about its axis.
Rigid3d LookAt(const Eigen::Vector3d& c_w, const Eigen::Vector3d& target_w, double roll) {
  const Eigen::Vector3d z = (target_w - c_w).normalized();
  const Eigen::Vector3d helper =
      std::abs(z.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d x = helper.cross(z).normalized();
  const Eigen::Vector3d x_rolled = std::cos(roll) * x + std::sin(roll) * z.cross(x);
  Eigen::Matrix3d R;
  R << x_rolled, z.cross(x_rolled), z;
  return Rigid3d(R, c_w);
}

Pose6d MakePose(double tx, double ty, double tz, double a_deg, double b_deg, double g_deg) {
  Pose6d pose;
  pose << tx, ty, tz, a_deg * kDeg, b_deg * kDeg, g_deg * kDeg;
  return pose;
}

struct LowDistortionScene {
  std::unique_ptr<ProjectiveSensor> camera;
  CalibrationProblemInput input;
  SystemState truth;
};

// Intrinsics of the polynomial model: c, K1, K2, K3, P1, P2, sx, sy, cx, cy.
LowDistortionScene MakeLowDistortionScene(std::uint64_t seed, double noise_px) {
  LowDistortionScene scene;
  std::string error;
  scene.camera = testing::CreateBuiltSensor(
      "camera",
      R"({"plugin": "camera", "distortion": "polynomial", "image_size_px": [640, 480]})",
      &error);
  EXPECT_NE(scene.camera, nullptr) << error;
  if (scene.camera == nullptr) return scene;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);

  SystemState& truth = scene.truth;
  truth.robot = testing::Ur5eModel();
  truth.offsets.assign(static_cast<size_t>(kParametersPerJoint * truth.robot.NumJoints()), 0.0);
  truth.hand_eye = MakePose(0.03, -0.05, 0.08, 5, -10, 90);
  truth.world_base.push_back(MakePose(0.5, 0.1, -0.2, 0, 180, 30));
  truth.sensor_plugin = "camera";
  truth.distortion = "polynomial";
  for (const ParameterInfo& info : scene.camera->Parameters()) {
    truth.intrinsic_names.push_back(info.name);
    truth.intrinsic_units.push_back(info.unit);
  }
  // f = c / sx = 3.3 mm / 6 um = 550 px; 0.4 % radial distortion at the corner.
  truth.intrinsics = {3.3e-3, -700.0, 0.0, 0.0, 0.0, 0.0, 6e-6, 6e-6, 322.0, 243.0};

  std::vector<ControlPoint> grid;
  for (int row = 0; row < 10; ++row) {
    for (int col = 0; col < 10; ++col) {
      grid.push_back({10 * row + col, Eigen::Vector3d(0.025 * col, 0.025 * row, 0.0), 0.0});
    }
  }
  const Eigen::Vector3d centre_w(0.1125, 0.1125, 0.0);
  const Rigid3d T_b_w = truth.T_b_w(0);
  std::vector<CaptureObservations> captures;
  for (int attempt = 0; attempt < 5000 && captures.size() < 13; ++attempt) {
    const double tilt = 40.0 * kDeg * std::sqrt(0.5 * (unit(rng) + 1.0));
    const double azimuth = M_PI * unit(rng);
    const Eigen::Vector3d direction(std::sin(tilt) * std::cos(azimuth),
                                    std::sin(tilt) * std::sin(azimuth), std::cos(tilt));
    const double distance = 0.42 + 0.08 * unit(rng);
    const Eigen::Vector3d look_at = centre_w + Eigen::Vector3d(0.03 * unit(rng), 0.03 * unit(rng), 0);
    const Rigid3d T_w_s = LookAt(centre_w + distance * direction, look_at, M_PI * unit(rng));
    const Rigid3d T_s_w = T_w_s.Inverse();
    CaptureObservations capture;
    capture.T_b_t = T_b_w * T_w_s * truth.T_s_t();
    capture.label = "captures[" + std::to_string(captures.size()) + "]";
    for (const ControlPoint& point : grid) {
      Eigen::Vector2d pixel;
      if (!scene.camera->Project(truth.intrinsics.data(), T_s_w * point.p_w, &pixel, nullptr,
                                 nullptr)) {
        continue;
      }
      if (pixel.x() < 5 || pixel.y() < 5 || pixel.x() > 634 || pixel.y() > 474) continue;
      pixel += noise_px * Eigen::Vector2d(gauss(rng), gauss(rng));
      capture.points.push_back({point.id, pixel});
    }
    if (capture.points.size() < grid.size()) continue;  // the whole grid in view
    captures.push_back(std::move(capture));
  }
  EXPECT_EQ(captures.size(), 13u);

  CalibrationProblemInput& input = scene.input;
  input.start = truth;
  input.start.intrinsics = {3.5e-3, 0.0, 0.0, 0.0, 0.0, 0.0, 6e-6, 6e-6, 320.0, 240.0};
  for (int k = 0; k < 3; ++k) {
    input.start.hand_eye(k) += 0.005 * unit(rng);
    input.start.world_base[0](k) += 0.005 * unit(rng);
    input.start.hand_eye(k + 3) += 0.02 * unit(rng);
    input.start.world_base[0](k + 3) += 0.02 * unit(rng);
  }
  for (const NamedValue& value : FlattenState(truth)) {
    if (value.name.rfind("hand_eye.", 0) == 0 || value.name.rfind("world_base[", 0) == 0) {
      input.estimated.push_back(value.name);
    }
  }
  for (const ParameterInfo& info : scene.camera->Parameters()) {
    if (!info.fixed_by_default) input.estimated.push_back("camera." + info.name);
  }
  input.captures = std::move(captures);
  input.control_points = grid;
  input.sensor = scene.camera.get();
  return scene;
}

TEST(Convergence, LowDistortionPolynomialCameraConvergesInSigmaUnits) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const LowDistortionScene scene = MakeLowDistortionScene(seed, 0.2);
    ASSERT_NE(scene.camera, nullptr);
    CalibrationOptions options;
    const StatusOr<CalibrationResult> result = Calibrate(scene.input, options);
    ASSERT_TRUE(result.ok()) << result.status().message();
    CalibrationOptions ceres_only = options;
    ceres_only.sigma_step_tolerance = 0.0;
    const StatusOr<CalibrationResult> old = Calibrate(scene.input, ceres_only);
    ASSERT_TRUE(old.ok()) << old.status().message();
    std::printf("seed %llu: sigma rule %d iterations (%s), Ceres tolerances alone %d (%s)\n",
                static_cast<unsigned long long>(seed), result->iterations,
                result->converged ? "converged" : "NOT converged", old->iterations,
                old->converged ? "converged" : "NOT converged");
    for (const ParameterEstimate& p : result->parameters) {
      if (p.name.rfind("camera.", 0) == 0 && p.estimated) {
        std::printf("  %-10s %12.5g +- %10.3g  T %10.3g\n", p.name.c_str(), p.value, p.std, p.T);
      }
    }
    for (const std::string& note : result->notes) std::printf("  note: %s\n", note.c_str());
    EXPECT_TRUE(result->converged) << result->solver_message;
    EXPECT_LE(result->iterations, 20);
    EXPECT_GT(result->last_step_in_sigma, 0.0);
    EXPECT_LT(result->last_step_in_sigma, options.sigma_step_tolerance);
    // K2 and K3 are reported as not determined, each with a note that names
    // it and says how to fix it; the well-determined parameters are not.
    std::vector<std::string> undetermined;
    for (const UndeterminedParameter& p : result->undetermined) undetermined.push_back(p.name);
    EXPECT_NE(std::find(undetermined.begin(), undetermined.end(), "camera.K2"), undetermined.end());
    EXPECT_NE(std::find(undetermined.begin(), undetermined.end(), "camera.K3"), undetermined.end());
    for (const char* determined : {"camera.c", "camera.sx", "camera.cx", "camera.cy", "camera.K1"}) {
      EXPECT_EQ(std::find(undetermined.begin(), undetermined.end(), determined), undetermined.end())
          << determined;
    }
    int fix_notes = 0;
    for (const std::string& note : result->notes) {
      if (note.find("camera.K3 is not determined") != std::string::npos &&
          note.find("--fix camera.K3") != std::string::npos) {
        ++fix_notes;
      }
    }
    EXPECT_EQ(fix_notes, 1);
    // The rule stops at a solution: sigma0 and the well-determined
    // parameters agree with the 100-iteration run far inside their sigma.
    EXPECT_NEAR(result->sigma0, old->sigma0, 1e-3 * old->sigma0);
    for (size_t k = 0; k < result->parameters.size(); ++k) {
      const ParameterEstimate& p = result->parameters[k];
      if (p.estimated && p.name != "camera.K2" && p.name != "camera.K3") {
        EXPECT_NEAR(p.value, old->parameters[k].value, 0.1 * p.std) << p.name;
      }
    }
  }
}

}  // namespace
}  // namespace robocal
