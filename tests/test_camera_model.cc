// The camera sensor plugin (plugins/camera, docs/camera-models.md): the
// HALCON-style interior orientation of paper eqs. (15)-(18) with the division
// (16) and the polynomial (17) distortion model, tested through the loaded
// plugin. Also the structured-light plugin's interface.
//
// Randomized trials use fixed seeds, printed with each failure (SCOPED_TRACE).
#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "plugin_test_util.h"
#include "robocal/plugin_registry.h"
#include "support/gradient_check.h"
#include "test_paths.h"

namespace robocal {
namespace {

using testing::CreateBuiltSensor;

// One camera: distortion model, image size and interior orientation in the
// plugin's order (c, distortion..., sx, sy, cx, cy), SI / px.
struct CameraCase {
  std::string name;
  std::string distortion;
  int width = 0;
  int height = 0;
  std::vector<double> intrinsics;

  double c() const { return intrinsics.front(); }
  double sx() const { return intrinsics[intrinsics.size() - 4]; }
  double sy() const { return intrinsics[intrinsics.size() - 3]; }
  double cx() const { return intrinsics[intrinsics.size() - 2]; }
  double cy() const { return intrinsics[intrinsics.size() - 1]; }
  // Half the sensor diagonal [m]: about the largest r_d inside the image.
  double MaxImageRadius() const { return 0.5 * std::hypot(width * sx(), height * sy()); }
};

std::string SensorJson(const CameraCase& camera) {
  return R"({"plugin": "camera", "distortion": ")" + camera.distortion +
         R"(", "image_size_px": [)" + std::to_string(camera.width) + ", " +
         std::to_string(camera.height) + "]}";
}

// The paper's simulated camera (Section 7.3) and variants with stronger
// barrel / pincushion distortion and none at all.
std::vector<CameraCase> DivisionCases() {
  return {
      {"paper_division", "division", 1280, 1024, {8.43e-3, 2000.0, 5.21e-6, 5.2e-6, 645.0, 502.0}},
      {"strong_barrel", "division", 1280, 1024, {6.0e-3, -15000.0, 5.2e-6, 5.2e-6, 630.5, 520.25}},
      {"strong_pincushion", "division", 1280, 1024,
       {12.0e-3, 20000.0, 5.2e-6, 5.3e-6, 640.0, 512.0}},
      {"no_distortion", "division", 2448, 2440, {12.0e-3, 0.0, 3.45e-6, 3.45e-6, 1224.0, 1220.0}},
  };
}

// NOTES.md's real IDS camera (Section 7.4), a strong barrel lens with
// decentering, a barrel lens whose polynomial folds outside the image, and
// the pure pinhole.
std::vector<CameraCase> PolynomialCases() {
  return {
      {"real_ids_polynomial", "polynomial", 2448, 2440,
       {12.123e-3, 661.24, -5.063e6, 112.398e9, 13.198e-3, -21.494e-3, 3.45e-6, 3.45e-6,
        1214.214, 1020.814}},
      {"barrel_decentered", "polynomial", 1280, 1024,
       {8.0e-3, -3000.0, 2.0e6, -1.0e10, 0.2, -0.15, 5.2e-6, 5.25e-6, 650.0, 500.0}},
      {"folding_barrel", "polynomial", 1280, 1024,
       {8.0e-3, -2000.0, 0.0, 2.0e9, 0.0, 0.0, 5.2e-6, 5.2e-6, 640.0, 512.0}},
      {"no_distortion_polynomial", "polynomial", 1280, 1024,
       {8.0e-3, 0.0, 0.0, 0.0, 0.0, 0.0, 5.2e-6, 5.2e-6, 640.0, 512.0}},
  };
}

std::vector<CameraCase> AllCases() {
  std::vector<CameraCase> cases = DivisionCases();
  for (const CameraCase& camera : PolynomialCases()) cases.push_back(camera);
  return cases;
}

std::unique_ptr<ProjectiveSensor> MakeCamera(const CameraCase& camera) {
  std::string error;
  std::unique_ptr<ProjectiveSensor> sensor = CreateBuiltSensor("camera", SensorJson(camera), &error);
  EXPECT_NE(sensor, nullptr) << camera.name << ": " << error;
  if (sensor != nullptr) {
    EXPECT_EQ(sensor->NumParameters(), static_cast<int>(camera.intrinsics.size()));
  }
  return sensor;
}

// Eqs. (16) and (17) written out once more, independently of the plugin:
// p_u = U(p_d) for the case's distortion model.
Eigen::Vector2d UndistortedByEquation(const CameraCase& camera, const Eigen::Vector2d& p_d) {
  const double x = p_d.x(), y = p_d.y(), r2 = x * x + y * y;
  const std::vector<double>& k = camera.intrinsics;
  if (camera.distortion == "division") return p_d / (1.0 + k[1] * r2);  // (16)
  const double radial = 1.0 + k[1] * r2 + k[2] * r2 * r2 + k[3] * r2 * r2 * r2;
  return Eigen::Vector2d(x * radial + k[4] * (r2 + 2 * x * x) + 2 * k[5] * x * y,  // (17)
                         y * radial + 2 * k[4] * x * y + k[5] * (r2 + 2 * y * y));
}

// A random visible point: a random pixel of the image, unprojected, at a
// random depth in [0.2, 2] m.
Eigen::Vector3d RandomVisiblePoint(const ProjectiveSensor& sensor, const CameraCase& camera,
                                   std::mt19937* rng) {
  std::uniform_real_distribution<double> column(0.0, camera.width - 1.0);
  std::uniform_real_distribution<double> row(0.0, camera.height - 1.0);
  std::uniform_real_distribution<double> depth(0.2, 2.0);
  Eigen::Vector3d ray_s;
  const bool ok = sensor.Unproject(camera.intrinsics.data(),
                                   Eigen::Vector2d(column(*rng), row(*rng)), &ray_s);
  EXPECT_TRUE(ok);
  return depth(*rng) * ray_s;
}

// Central-difference step for an interior-orientation parameter: small
// against the scale on which the projection is nonlinear in it (r_max is
// the largest distorted radius in the image), large against roundoff.
double IntrinsicStep(const std::string& name, double value, double r_max) {
  const double r2 = r_max * r_max;
  if (name == "c" || name == "sx" || name == "sy") return 1e-5 * std::abs(value);
  if (name == "kappa" || name == "K1") return 1e-6 / r2;
  if (name == "K2") return 1e-6 / (r2 * r2);
  if (name == "K3") return 1e-6 / (r2 * r2 * r2);
  if (name == "P1" || name == "P2") return 1e-6 / r_max;
  return 1e-2;  // cx, cy [px]; the projection is linear in them.
}

// Jacobian columns against central differences (support/gradient_check.h):
// |a - n| <= 1e-6 |n| + roundoff floor, where the floor is the pixel roundoff
// (~1e-11 px, pixel values up to a few thousand) over 2 h.
const testing::GradientTolerance kCameraJacobianTolerance = [] {
  testing::GradientTolerance tolerance;
  tolerance.relative = 1e-6;
  tolerance.roundoff = 1e-11;
  return tolerance;
}();

TEST(CameraPluginTest, AnswersItsInterface) {
  std::string error;
  const PluginInfo* info = testing::LoadBuiltPlugin("camera", &error);
  ASSERT_NE(info, nullptr) << error;
  EXPECT_EQ(info->abi_version, kPluginAbiVersion);
  EXPECT_EQ(info->kind, PluginKind::kSensor);
  EXPECT_STREQ(info->name, "camera");
  EXPECT_STREQ(info->build_tag, HostBuildTag());

  const std::unique_ptr<ProjectiveSensor> division = MakeCamera(DivisionCases()[0]);
  ASSERT_NE(division, nullptr);
  EXPECT_EQ(division->Name(), "camera");
  EXPECT_EQ(division->DistortionModel(), "division");
  EXPECT_TRUE(division->IsProjective());
  EXPECT_EQ(division->ImageWidth(), 1280);
  EXPECT_EQ(division->ImageHeight(), 1024);

  const std::unique_ptr<ProjectiveSensor> polynomial = MakeCamera(PolynomialCases()[0]);
  ASSERT_NE(polynomial, nullptr);
  EXPECT_EQ(polynomial->DistortionModel(), "polynomial");
  EXPECT_EQ(polynomial->ImageWidth(), 2448);
  EXPECT_EQ(polynomial->ImageHeight(), 2440);
}

TEST(CameraPluginTest, ParametersHaveTheHalconNamesUnitsAndOrder) {
  struct Expected {
    const char* name;
    const char* unit;
    bool fixed;
  };
  const std::vector<Expected> division = {{"c", "m", false},    {"kappa", "m^-2", false},
                                          {"sx", "m/px", false}, {"sy", "m/px", true},
                                          {"cx", "px", false},   {"cy", "px", false}};
  const std::vector<Expected> polynomial = {
      {"c", "m", false},     {"K1", "m^-2", false}, {"K2", "m^-4", false}, {"K3", "m^-6", false},
      {"P1", "m^-1", false}, {"P2", "m^-1", false}, {"sx", "m/px", false}, {"sy", "m/px", true},
      {"cx", "px", false},   {"cy", "px", false}};
  for (const auto& [camera, expected] :
       {std::make_pair(DivisionCases()[0], division),
        std::make_pair(PolynomialCases()[0], polynomial)}) {
    const std::unique_ptr<ProjectiveSensor> sensor = MakeCamera(camera);
    ASSERT_NE(sensor, nullptr);
    const std::vector<ParameterInfo>& parameters = sensor->Parameters();
    ASSERT_EQ(parameters.size(), expected.size()) << camera.distortion;
    for (size_t j = 0; j < expected.size(); ++j) {
      EXPECT_EQ(parameters[j].name, expected[j].name) << camera.distortion << " #" << j;
      EXPECT_EQ(parameters[j].unit, expected[j].unit) << parameters[j].name;
      EXPECT_EQ(parameters[j].fixed_by_default, expected[j].fixed) << parameters[j].name;
    }
  }
}

TEST(CameraPluginTest, RejectsABadDistortionNameNamingTheField) {
  std::string error;
  const auto sensor = CreateBuiltSensor(
      "camera", R"({"plugin": "camera", "distortion": "brown", "image_size_px": [1280, 1024]})",
      &error);
  EXPECT_EQ(sensor, nullptr);
  EXPECT_NE(error.find("sensor.distortion"), std::string::npos) << error;
  EXPECT_NE(error.find("\"division\""), std::string::npos) << error;
  EXPECT_NE(error.find("\"polynomial\""), std::string::npos) << error;
  EXPECT_NE(error.find("brown"), std::string::npos) << error;
}

TEST(CameraPluginTest, AcceptsStartValuesNamingItsParameters) {
  std::string error;
  EXPECT_NE(CreateBuiltSensor("camera", R"({"plugin": "camera", "distortion": "polynomial",
      "image_size_px": [2448, 2440], "start": {"c": 0.012, "K1": 0.0, "K2": 0.0, "K3": 0.0,
      "P1": 0.0, "P2": 0.0, "sx": 3.45e-6, "sy": 3.45e-6, "cx": 1224, "cy": 1220}})", &error),
            nullptr)
      << error;
  EXPECT_NE(CreateBuiltSensor("camera", R"({"distortion": "division", "image_size_px": [8, 8],
      "start": {"kappa": -100.0}, "note": "host keys are ignored"})", &error),
            nullptr)
      << error;
}

TEST(CameraPluginTest, RejectsOtherBadConfigsNamingTheField) {
  const std::vector<std::pair<std::string, std::string>> bad = {
      {R"({"plugin": "camera", "image_size_px": [1280, 1024]})", "sensor.distortion"},
      {R"({"distortion": 3, "image_size_px": [1280, 1024]})", "sensor.distortion"},
      {R"({"distortion": "division"})", "sensor.image_size_px"},
      {R"({"distortion": "division", "image_size_px": [1280]})", "sensor.image_size_px"},
      {R"({"distortion": "division", "image_size_px": [1280, -4]})", "sensor.image_size_px"},
      {R"({"distortion": "division", "image_size_px": [1280.5, 1024]})", "sensor.image_size_px"},
      {R"({"plugin": "structured_light", "distortion": "division", "image_size_px": [8, 8]})",
       "sensor.plugin"},
      {R"({"distortion": "division", "image_size_px": [8, 8], "start": {"K1": 0.0}})",
       "sensor.start.K1"},
      {R"({"distortion": "polynomial", "image_size_px": [8, 8], "start": {"kappa": 0.0}})",
       "sensor.start.kappa"},
      {R"({"distortion": "division", "image_size_px": [8, 8], "start": [0.008]})", "sensor.start"},
      {R"(not json)", "sensor"},
      {R"([1, 2])", "sensor"},
  };
  for (const auto& [json, field] : bad) {
    std::string error;
    EXPECT_EQ(CreateBuiltSensor("camera", json, &error), nullptr) << json;
    EXPECT_EQ(error.rfind(field + ":", 0), 0u) << json << " gave: " << error;
  }
}

// Unproject then Project over a 41 x 41 grid covering the whole image, at
// depths 0.25..4 m: the pixel comes back to < 1e-9 px.
TEST(CameraModelTest, UnprojectProjectRoundTripOverPixelGrid) {
  for (const CameraCase& camera : AllCases()) {
    SCOPED_TRACE(camera.name);
    const std::unique_ptr<ProjectiveSensor> sensor = MakeCamera(camera);
    ASSERT_NE(sensor, nullptr);
    double max_error_px = 0.0;
    constexpr int kSteps = 40;
    for (int row = 0; row <= kSteps; ++row) {
      for (int column = 0; column <= kSteps; ++column) {
        const Eigen::Vector2d pixel(column * (camera.width - 1.0) / kSteps,
                                    row * (camera.height - 1.0) / kSteps);
        Eigen::Vector3d ray_s;
        ASSERT_TRUE(sensor->Unproject(camera.intrinsics.data(), pixel, &ray_s))
            << pixel.transpose();
        EXPECT_EQ(ray_s.z(), 1.0);
        const double depth = 0.25 * std::pow(2.0, (row + column) % 5);
        Eigen::Vector2d projected;
        ASSERT_TRUE(sensor->Project(camera.intrinsics.data(), depth * ray_s, &projected, nullptr,
                                    nullptr))
            << pixel.transpose();
        max_error_px = std::max(max_error_px, (projected - pixel).norm());
      }
    }
    EXPECT_LT(max_error_px, 1e-9);
    std::cout << "[ camera ] " << camera.name << ": pixel grid round trip max error "
              << max_error_px << " px\n";
  }
}

// Project then Unproject for random points in front of the camera (directions
// up to 1.1 x the image's half field of view): the ray is p_s / z_s
// (sensor_model.h invariant). Points outside the model's domain return false
// in Project and are skipped; at least 90 % must project.
TEST(CameraModelTest, ProjectUnprojectGivesTheRayOfThePoint) {
  for (const CameraCase& camera : AllCases()) {
    SCOPED_TRACE(camera.name);
    const std::unique_ptr<ProjectiveSensor> sensor = MakeCamera(camera);
    ASSERT_NE(sensor, nullptr);
    const unsigned seed = 20240301;
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::mt19937 rng(seed);
    // The image's field of view: largest |x_s / z_s|, |y_s / z_s| of the rays
    // through its corners and edge midpoints.
    double half_x = 0.0, half_y = 0.0;
    for (const double u : {0.0, 0.5, 1.0}) {
      for (const double v : {0.0, 0.5, 1.0}) {
        Eigen::Vector3d ray_s;
        ASSERT_TRUE(sensor->Unproject(camera.intrinsics.data(),
                                      {u * (camera.width - 1), v * (camera.height - 1)}, &ray_s));
        half_x = std::max(half_x, 1.1 * std::abs(ray_s.x()));
        half_y = std::max(half_y, 1.1 * std::abs(ray_s.y()));
      }
    }
    std::uniform_real_distribution<double> slope_x(-half_x, half_x), slope_y(-half_y, half_y);
    std::uniform_real_distribution<double> depth(0.1, 3.0);
    int projected_count = 0;
    double max_error = 0.0;
    constexpr int kTrials = 2000;
    for (int trial = 0; trial < kTrials; ++trial) {
      const double z = depth(rng);
      const Eigen::Vector3d p_s(slope_x(rng) * z, slope_y(rng) * z, z);
      Eigen::Vector2d pixel;
      if (!sensor->Project(camera.intrinsics.data(), p_s, &pixel, nullptr, nullptr)) continue;
      ++projected_count;
      Eigen::Vector3d ray_s;
      ASSERT_TRUE(sensor->Unproject(camera.intrinsics.data(), pixel, &ray_s)) << p_s.transpose();
      max_error = std::max(max_error, (ray_s - p_s / p_s.z()).norm());
    }
    EXPECT_GE(projected_count, kTrials * 9 / 10);
    EXPECT_LT(max_error, 1e-12);
    std::cout << "[ camera ] " << camera.name << ": " << projected_count << " of " << kTrials
              << " points projected, ray max error " << max_error << "\n";
  }
}

// The projected pixel satisfies eq. (16) / (17) written out independently
// in this test: U((p_i - c_p) * s) = c (x_s, y_s) / z_s, to 1e-15 m
// (the Newton inverse is converged to machine precision, not just 1e-12 m).
TEST(CameraModelTest, ProjectedPixelSatisfiesTheDistortionEquation) {
  for (const CameraCase& camera : AllCases()) {
    SCOPED_TRACE(camera.name);
    const std::unique_ptr<ProjectiveSensor> sensor = MakeCamera(camera);
    ASSERT_NE(sensor, nullptr);
    const unsigned seed = 7;
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::mt19937 rng(seed);
    double max_error_m = 0.0;
    for (int trial = 0; trial < 500; ++trial) {
      const Eigen::Vector3d p_s = RandomVisiblePoint(*sensor, camera, &rng);
      Eigen::Vector2d pixel;
      ASSERT_TRUE(sensor->Project(camera.intrinsics.data(), p_s, &pixel, nullptr, nullptr));
      const Eigen::Vector2d p_d((pixel.x() - camera.cx()) * camera.sx(),
                                (pixel.y() - camera.cy()) * camera.sy());
      const Eigen::Vector2d p_u = camera.c() * p_s.head<2>() / p_s.z();  // (15)
      max_error_m = std::max(max_error_m, (UndistortedByEquation(camera, p_d) - p_u).norm());
    }
    EXPECT_LT(max_error_m, 1e-15);
    std::cout << "[ camera ] " << camera.name << ": eq. (16)/(17) residual at the projected "
              << "pixel max " << max_error_m << " m\n";
  }
}

// With zero distortion both models are the pinhole x_i = c x_s / (z_s sx) + cx.
TEST(CameraModelTest, ZeroDistortionIsThePinhole) {
  for (const CameraCase& camera : {DivisionCases()[3], PolynomialCases()[3]}) {
    SCOPED_TRACE(camera.name);
    const std::unique_ptr<ProjectiveSensor> sensor = MakeCamera(camera);
    ASSERT_NE(sensor, nullptr);
    const Eigen::Vector3d p_s(0.13, -0.07, 0.9);
    Eigen::Vector2d pixel;
    ASSERT_TRUE(sensor->Project(camera.intrinsics.data(), p_s, &pixel, nullptr, nullptr));
    EXPECT_NEAR(pixel.x(), camera.c() * p_s.x() / (p_s.z() * camera.sx()) + camera.cx(), 1e-10);
    EXPECT_NEAR(pixel.y(), camera.c() * p_s.y() / (p_s.z() * camera.sy()) + camera.cy(), 1e-10);
  }
}

// d p_i / d p_s (2 x 3) and d p_i / d i (2 x N) against central differences,
// relative 1e-6, over 300 random visible points per camera. Steps: 1e-5 |p_s|
// for the point, IntrinsicStep() for the interior orientation.
TEST(CameraModelTest, JacobiansMatchCentralDifferences) {
  for (const CameraCase& camera : AllCases()) {
    SCOPED_TRACE(camera.name);
    const std::unique_ptr<ProjectiveSensor> sensor = MakeCamera(camera);
    ASSERT_NE(sensor, nullptr);
    const std::vector<ParameterInfo>& parameters = sensor->Parameters();
    const unsigned seed = 12345;
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::mt19937 rng(seed);
    const double r_max = camera.MaxImageRadius();
    double max_relative_point = 0.0, max_relative_intrinsics = 0.0;
    for (int trial = 0; trial < 300; ++trial) {
      const Eigen::Vector3d p_s = RandomVisiblePoint(*sensor, camera, &rng);
      Eigen::Vector2d pixel;
      Eigen::Matrix<double, 2, 3> d_pi_d_ps;
      Eigen::Matrix<double, 2, Eigen::Dynamic> d_pi_d_intrinsics;
      ASSERT_TRUE(sensor->Project(camera.intrinsics.data(), p_s, &pixel, &d_pi_d_ps,
                                  &d_pi_d_intrinsics));
      ASSERT_EQ(d_pi_d_intrinsics.cols(), sensor->NumParameters());
      // The Jacobians do not change the pixel.
      Eigen::Vector2d pixel_without_jacobians;
      ASSERT_TRUE(sensor->Project(camera.intrinsics.data(), p_s, &pixel_without_jacobians,
                                  nullptr, nullptr));
      EXPECT_EQ(pixel, pixel_without_jacobians);

      // Two blocks: the point p_s and the interior orientation i.
      const testing::BlockFunction project = [&sensor](const testing::ParameterBlocks& x,
                                                       Eigen::VectorXd* value) {
        Eigen::Vector2d out;
        if (!sensor->Project(x[1].data(), Eigen::Vector3d(x[0][0], x[0][1], x[0][2]), &out,
                             nullptr, nullptr)) {
          return false;
        }
        *value = out;
        return true;
      };
      const double point_step = 1e-5 * p_s.norm();
      const testing::StepRule steps = [&](int block, int column, double value, double) {
        return block == 0 ? point_step : IntrinsicStep(parameters[column].name, value, r_max);
      };
      const testing::GradientCheckResult check = testing::CheckJacobians(
          project, {{p_s.x(), p_s.y(), p_s.z()}, camera.intrinsics},
          {Eigen::MatrixXd(d_pi_d_ps), Eigen::MatrixXd(d_pi_d_intrinsics)}, steps);
      EXPECT_TRUE(check.Within(kCameraJacobianTolerance)) << "trial " << trial;
      for (const testing::ColumnError& column : check.columns) {
        // Relative errors only where the step response is well above roundoff.
        if (column.numeric_norm * column.step <= 1e-6) continue;
        double& largest = column.block == 0 ? max_relative_point : max_relative_intrinsics;
        largest = std::max(largest, column.Relative());
      }
    }
    std::cout << "[ camera ] " << camera.name << ": Jacobian max relative error vs central "
              << "differences: point " << max_relative_point << ", intrinsics "
              << max_relative_intrinsics << "\n";
  }
}

TEST(CameraModelTest, RejectsPointsBehindOrInTheCameraPlane) {
  for (const CameraCase& camera : AllCases()) {
    SCOPED_TRACE(camera.name);
    const std::unique_ptr<ProjectiveSensor> sensor = MakeCamera(camera);
    ASSERT_NE(sensor, nullptr);
    Eigen::Vector2d pixel;
    Eigen::Matrix<double, 2, 3> d_pi_d_ps;
    Eigen::Matrix<double, 2, Eigen::Dynamic> d_pi_d_intrinsics;
    const double* intrinsics = camera.intrinsics.data();
    EXPECT_TRUE(sensor->Project(intrinsics, {0.01, -0.02, 1.0}, &pixel, nullptr, nullptr));
    EXPECT_FALSE(sensor->Project(intrinsics, {0.01, -0.02, -1.0}, &pixel, nullptr, nullptr));
    EXPECT_FALSE(sensor->Project(intrinsics, {0.01, -0.02, -1.0}, &pixel, &d_pi_d_ps,
                                 &d_pi_d_intrinsics));
    EXPECT_FALSE(sensor->Project(intrinsics, {0.0, 0.0, -1e-9}, &pixel, nullptr, nullptr));
    EXPECT_FALSE(sensor->Project(intrinsics, {0.01, 0.02, 0.0}, &pixel, nullptr, nullptr));
    EXPECT_FALSE(sensor->Project(intrinsics, {0.0, 0.0, -0.0}, &pixel, nullptr, nullptr));
    EXPECT_FALSE(sensor->Project(intrinsics, {0.0, 0.0, std::nan("")}, &pixel, nullptr, nullptr));
  }
}

// Paper camera, kappa = 2000 m^-2: the analytic inverse exists for
// 1 - 4 kappa r_u^2 > 0, i.e. |x_s / z_s| < 1 / (c sqrt(4 kappa)) = 1.3263.
// Pixels with kappa r_d^2 >= 1 are not images of any point.
TEST(CameraModelTest, DivisionModelRejectsPointsBeyondItsInvertibleRange) {
  const CameraCase camera = DivisionCases()[0];
  const std::unique_ptr<ProjectiveSensor> sensor = MakeCamera(camera);
  ASSERT_NE(sensor, nullptr);
  const double* intrinsics = camera.intrinsics.data();
  Eigen::Vector2d pixel;
  EXPECT_TRUE(sensor->Project(intrinsics, {1.30, 0.0, 1.0}, &pixel, nullptr, nullptr));
  EXPECT_FALSE(sensor->Project(intrinsics, {1.35, 0.0, 1.0}, &pixel, nullptr, nullptr));
  EXPECT_FALSE(sensor->Project(intrinsics, {0.0, -1.0, 0.7}, &pixel, nullptr, nullptr));
  Eigen::Vector3d ray_s;
  // kappa r_d^2 = 1 at r_d = 22.36 mm = 4292 px (sx = 5.21 um).
  EXPECT_TRUE(sensor->Unproject(intrinsics, {camera.cx() + 4000.0, camera.cy()}, &ray_s));
  EXPECT_FALSE(sensor->Unproject(intrinsics, {camera.cx() + 4400.0, camera.cy()}, &ray_s));

  // Barrel (kappa = -15000): every point projects, but pixels with
  // 1 + kappa r_d^2 <= 0 (r_d >= 8.165 mm = 1570 px) map to infinity.
  const CameraCase barrel = DivisionCases()[1];
  const std::unique_ptr<ProjectiveSensor> barrel_sensor = MakeCamera(barrel);
  ASSERT_NE(barrel_sensor, nullptr);
  EXPECT_TRUE(barrel_sensor->Project(barrel.intrinsics.data(), {50.0, 40.0, 1.0}, &pixel, nullptr,
                                     nullptr));
  EXPECT_LT(std::hypot(pixel.x() - barrel.cx(), pixel.y() - barrel.cy()), 1570.0);
  EXPECT_TRUE(barrel_sensor->Unproject(barrel.intrinsics.data(),
                                       {barrel.cx() + 1500.0, barrel.cy()}, &ray_s));
  EXPECT_FALSE(barrel_sensor->Unproject(barrel.intrinsics.data(),
                                        {barrel.cx() + 1600.0, barrel.cy()}, &ray_s));
}

// "folding_barrel": r_u(r) = r (1 - 2000 r^2 + 2e9 r^6) increases up to
// r = 13.43 mm (r_u = 8.74 mm), decreases, and rises again beyond 23.3 mm.
// Project has no solution on the physical branch for r_u > 8.74 mm; Unproject
// refuses pixels beyond the first fold even where the Jacobian is regular again.
TEST(CameraModelTest, PolynomialModelRejectsPointsBeyondTheFold) {
  const CameraCase camera = PolynomialCases()[2];
  const std::unique_ptr<ProjectiveSensor> sensor = MakeCamera(camera);
  ASSERT_NE(sensor, nullptr);
  const double* intrinsics = camera.intrinsics.data();
  Eigen::Vector2d pixel;
  // x_u = c x_s / z_s: 4 mm and 8 mm are on the branch, 10 mm and 16 mm are not.
  EXPECT_TRUE(sensor->Project(intrinsics, {0.5, 0.0, 1.0}, &pixel, nullptr, nullptr));
  EXPECT_TRUE(sensor->Project(intrinsics, {0.0, 1.0, 1.0}, &pixel, nullptr, nullptr));
  EXPECT_FALSE(sensor->Project(intrinsics, {1.25, 0.0, 1.0}, &pixel, nullptr, nullptr));
  EXPECT_FALSE(sensor->Project(intrinsics, {2.0, 0.0, 1.0}, &pixel, nullptr, nullptr));
  Eigen::Vector3d ray_s;
  // r_d = 12.48 mm (2400 px) inside the fold, 15.6 mm (3000 px) past it,
  // 28.6 mm (5500 px) on the outer rising branch (det(dU/dp_d) > 0 there).
  EXPECT_TRUE(sensor->Unproject(intrinsics, {camera.cx() + 2400.0, camera.cy()}, &ray_s));
  EXPECT_FALSE(sensor->Unproject(intrinsics, {camera.cx() + 3000.0, camera.cy()}, &ray_s));
  EXPECT_FALSE(sensor->Unproject(intrinsics, {camera.cx() + 5500.0, camera.cy()}, &ray_s));
}

TEST(CameraModelTest, RejectsANonPhysicalInteriorOrientation) {
  for (const CameraCase& camera : {DivisionCases()[0], PolynomialCases()[0]}) {
    SCOPED_TRACE(camera.name);
    const std::unique_ptr<ProjectiveSensor> sensor = MakeCamera(camera);
    ASSERT_NE(sensor, nullptr);
    const size_t n = camera.intrinsics.size();
    for (const size_t index : {size_t{0}, n - 4, n - 3}) {
      std::vector<double> intrinsics = camera.intrinsics;
      intrinsics[index] = 0.0;  // c, sx or sy
      Eigen::Vector2d pixel;
      Eigen::Vector3d ray_s;
      EXPECT_FALSE(sensor->Project(intrinsics.data(), {0.01, 0.02, 1.0}, &pixel, nullptr, nullptr));
      EXPECT_FALSE(sensor->Unproject(intrinsics.data(), {100.0, 100.0}, &ray_s));
    }
  }
}

// The structured_light plugin from the build tree, as a point sensor.
std::unique_ptr<PointSensor> CreatePointSensor(const std::string& config, std::string* error) {
  const PluginRegistry registry({std::string(robocal::test_paths::BinaryDir()) + "/plugins"});
  StatusOr<std::unique_ptr<PointSensor>> sensor =
      registry.CreatePointSensor("structured_light", config);
  if (!sensor.ok()) {
    *error = sensor.message();
    return nullptr;
  }
  return std::move(sensor).value();
}

TEST(StructuredLightPluginTest, IsAPointSensorWithDepthScaleAndOffset) {
  std::string error;
  const PluginInfo* info = testing::LoadBuiltPlugin("structured_light", &error);
  ASSERT_NE(info, nullptr) << error;
  EXPECT_EQ(info->kind, PluginKind::kSensor);
  EXPECT_STREQ(info->name, "structured_light");

  const auto sensor = CreatePointSensor(
      R"({"plugin": "structured_light", "image_size_px": [1944, 1200]})", &error);
  ASSERT_NE(sensor, nullptr) << error;
  EXPECT_EQ(sensor->Name(), "structured_light");
  EXPECT_FALSE(sensor->IsProjective());
  EXPECT_EQ(sensor->AsPoint(), sensor.get());
  ASSERT_EQ(sensor->NumParameters(), 2);
  EXPECT_EQ(sensor->Parameters()[0].name, "depth_scale");
  EXPECT_EQ(sensor->Parameters()[1].name, "depth_offset");
  EXPECT_EQ(sensor->Parameters()[1].unit, "m");
  EXPECT_TRUE(sensor->Parameters()[0].fixed_by_default);
  EXPECT_TRUE(sensor->Parameters()[1].fixed_by_default);
  EXPECT_DOUBLE_EQ(sensor->MinRange(), 0.3);
  EXPECT_DOUBLE_EQ(sensor->MaxRange(), 1.2);
  std::vector<double> start;
  ASSERT_TRUE(sensor->StartValues({}, &start, &error)) << error;
  EXPECT_EQ(start, std::vector<double>({0.0, 0.0}));

  // The null interior orientation changes nothing.
  const Eigen::Vector3d m(0.05, -0.1, 0.8);
  const double zero[2] = {0.0, 0.0};
  Eigen::Vector3d p_s;
  sensor->CorrectPoint(zero, m, &p_s, nullptr, nullptr);
  EXPECT_LT((p_s - m).norm(), 1e-15);

  // p_s = m (1 + s) + o m / |m|, Jacobians against central differences.
  const double intrinsics[2] = {2e-3, -1.5e-3};
  Eigen::Matrix3d d_measured;
  Eigen::Matrix<double, 3, Eigen::Dynamic> d_intrinsics;
  sensor->CorrectPoint(intrinsics, m, &p_s, &d_measured, &d_intrinsics);
  EXPECT_LT((p_s - (m * (1 + 2e-3) - 1.5e-3 * m.normalized())).norm(), 1e-15);
  const testing::GradientCheckResult check = testing::CheckJacobians(
      [&](const testing::ParameterBlocks& x, Eigen::VectorXd* value) {
        Eigen::Vector3d corrected;
        sensor->CorrectPoint(x[1].data(), Eigen::Vector3d(x[0][0], x[0][1], x[0][2]), &corrected,
                             nullptr, nullptr);
        *value = corrected;
        return true;
      },
      {{m.x(), m.y(), m.z()}, {intrinsics[0], intrinsics[1]}},
      {Eigen::MatrixXd(d_measured), Eigen::MatrixXd(d_intrinsics)});
  testing::GradientTolerance tolerance;
  tolerance.relative = 1e-7;
  tolerance.roundoff = 1e-16;
  EXPECT_TRUE(check.Within(tolerance));
  // Default precision: isotropic 0.1 mm.
  EXPECT_LT((sensor->PointCovariance(m) - 1e-8 * Eigen::Matrix3d::Identity()).norm(), 1e-20);
  // Not a camera.
  const PluginRegistry registry({std::string(robocal::test_paths::BinaryDir()) + "/plugins"});
  const auto camera = registry.CreateCamera("structured_light", R"({"plugin": "structured_light"})");
  ASSERT_FALSE(camera.ok());
  EXPECT_NE(camera.message().find("is a 3D (point) sensor"), std::string::npos) << camera.message();
}

TEST(StructuredLightPluginTest, PrecisionAlongTheRayGrowsWithTheSquareOfTheDistance) {
  std::string error;
  const auto sensor = CreatePointSensor(
      R"({"plugin": "structured_light",
          "precision": {"model": "along_ray", "sigma_mm": 0.2, "lateral_fraction": 0.25},
          "working_range_m": [0.4, 1.0]})",
      &error);
  ASSERT_NE(sensor, nullptr) << error;
  EXPECT_DOUBLE_EQ(sensor->MinRange(), 0.4);
  for (double z : {0.5, 1.0}) {
    const Eigen::Vector3d m = z * Eigen::Vector3d(0.3, -0.2, 1.0).normalized();
    const Eigen::Matrix3d C = sensor->PointCovariance(m);
    const Eigen::Vector3d u = m.normalized();
    const double sigma_ray = 0.2e-3 * z * z;
    EXPECT_NEAR(std::sqrt(u.dot(C * u)), sigma_ray, 1e-15) << z;
    const Eigen::Vector3d lateral = u.cross(Eigen::Vector3d::UnitX()).normalized();
    EXPECT_NEAR(std::sqrt(lateral.dot(C * lateral)), 0.25 * sigma_ray, 1e-15) << z;
    EXPECT_LT((C - C.transpose()).norm(), 1e-24);
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(C).eigenvalues().minCoeff(), 0.0);
  }
}

TEST(StructuredLightPluginTest, RejectsBadConfigsNamingTheField) {
  const std::vector<std::pair<std::string, std::string>> bad = {
      {R"({"plugin": "structured_light", "distortion": "division"})", "sensor.distortion"},
      {R"({"plugin": "camera"})", "sensor.plugin"},
      {R"({"image_size_px": "big"})", "sensor.image_size_px"},
      {R"(3)", "sensor"},
      {R"({"precision": {"model": "gaussian"}})", "sensor.precision.model"},
      {R"({"precision": {"sigma_mm": -1}})", "sensor.precision.sigma_mm"},
      {R"({"working_range_m": [1.2, 0.3]})", "sensor.working_range_m"},
  };
  for (const auto& [json, field] : bad) {
    std::string error;
    EXPECT_EQ(CreatePointSensor(json, &error), nullptr) << json;
    EXPECT_NE(error.find("'structured_light': " + field + ":"), std::string::npos)
        << json << " gave: " << error;
  }
}

}  // namespace
}  // namespace robocal
