// Synthetic camera-robot problems for the adjustment tests, self-contained:
// a division-model pinhole camera (the camera plugin's model, written here
// again with autodiff so these tests do not depend on the plugin), the
// nominal UR5e, a planar grid target, and a numeric inverse kinematics that
// puts the camera at chosen viewpoints.
#pragma once

#include <cstdint>
#include <random>
#include <map>
#include <string>
#include <vector>

#include "robocal/calibration.h"
#include "robocal/sensor_model.h"
#include "robocal/system_state.h"

namespace robocal::testing {

// Intrinsics (c, kappa, sx, sy, cx, cy), HALCON units; sy fixed by default.
//   x_u = c x_s / z_s;  x_d = 2 x_u / (1 + sqrt(1 - 4 kappa r_u^2));  x_i = x_d / sx + cx.
class TestDivisionCamera : public ProjectiveSensor {
 public:
  TestDivisionCamera(int width = 1280, int height = 1024);
  std::string Name() const override { return "test_camera"; }
  std::string DistortionModel() const override { return "division"; }
  const std::vector<ParameterInfo>& Parameters() const override { return parameters_; }
  int ImageWidth() const override { return width_; }
  int ImageHeight() const override { return height_; }
  // c, sx, sy must be given; cx, cy default to the image centre, kappa to 0.
  bool StartValues(const std::map<std::string, double>& given, std::vector<double>* values,
                   std::string* error) const override {
    return StartValuesFrom(given, {{"cx", 0.5 * width_}, {"cy", 0.5 * height_}}, {"c", "sx", "sy"},
                           values, error);
  }
  bool Project(const double* intrinsics, const Eigen::Vector3d& p_s, Eigen::Vector2d* pixel,
               Eigen::Matrix<double, 2, 3>* d_pixel_d_point,
               Eigen::Matrix<double, 2, Eigen::Dynamic>* d_pixel_d_intrinsics) const override;
  bool Unproject(const double* intrinsics, const Eigen::Vector2d& pixel,
                 Eigen::Vector3d* ray_s) const override;

 private:
  int width_, height_;
  std::vector<ParameterInfo> parameters_;
};

// Nominal UR5e (docs: shared NOTES.md table).
RobotModel Ur5eModel();

// The default estimated offsets of a UR5e by the rules of NOTES.md
// ("Kinematics"): 18 names.
std::vector<std::string> Ur5eDefaultEstimatedOffsets();

struct SceneOptions {
  std::uint64_t seed = 1;
  int num_stations = 1;
  int poses_per_station = 15;
  double noise_px = 0.0;
  double offset_factor = 1.0;   // x Table 1 amplitudes
  bool sphere = false;          // Section 5.5: all cameras on a sphere looking at its centre
  double max_tilt_rad = 0.6;
  bool hand_eye_only = false;   // captures carry T_b_t instead of joints
};

struct SyntheticScene {
  SystemState truth;
  std::vector<CaptureObservations> captures;   // noisy observations of the truth
  std::vector<ControlPoint> control_points;
  std::vector<std::string> estimated;          // default estimated set
  TestDivisionCamera camera;
};

// Builds the scene; every capture sees >= 60 % of the points.
SyntheticScene MakeSyntheticScene(const SceneOptions& options);

// The start values of the paper (Section 5.4 / NOTES.md): offsets 0,
// camera c = 8 mm, kappa = 0, s = 5.2 um, principal point at the image
// centre; hand_eye and world_base perturbed from the truth by up to
// `pose_error_m` and `pose_error_rad`.
SystemState PerturbedStart(const SyntheticScene& scene, double pose_error_m,
                           double pose_error_rad, std::uint64_t seed);

// The adjustment input of a scene from `start`: its default estimated set,
// observations, control points and camera (which must outlive the input).
CalibrationProblemInput InputFor(const SyntheticScene& scene, const SystemState& start);

}  // namespace robocal::testing
