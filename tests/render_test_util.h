// Test helpers for the image renderer and the image targets: a minimal
// pinhole SensorModel and simple analytic targets with exact truth.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "robocal/sensor_model.h"
#include "robocal/target_model.h"

namespace robocal::testing {

// Pinhole camera, intrinsics (f [px], cx [px], cy [px]):
//   p_i = f (x_s, y_s) / z_s + (cx, cy).
class PinholeTestCamera : public SensorModel {
 public:
  PinholeTestCamera(int width, int height) : width_(width), height_(height) {
    params_ = {{"f", "px", false}, {"cx", "px", false}, {"cy", "px", false}};
  }
  std::string Name() const override { return "pinhole_test"; }
  bool IsProjective() const override { return true; }
  const std::vector<ParameterInfo>& Parameters() const override { return params_; }
  int ImageWidth() const override { return width_; }
  int ImageHeight() const override { return height_; }
  bool Project(const double* k, const Eigen::Vector3d& p_s, Eigen::Vector2d* pixel,
               Eigen::Matrix<double, 2, 3>*, Eigen::Matrix<double, 2, Eigen::Dynamic>*) const override {
    if (p_s.z() <= 0.0) return false;
    *pixel = Eigen::Vector2d(k[0] * p_s.x() / p_s.z() + k[1], k[0] * p_s.y() / p_s.z() + k[2]);
    return true;
  }
  bool Unproject(const double* k, const Eigen::Vector2d& pixel, Eigen::Vector3d* ray_s) const override {
    *ray_s = Eigen::Vector3d((pixel.x() - k[1]) / k[0], (pixel.y() - k[2]) / k[0], 1.0);
    return true;
  }

 private:
  int width_, height_;
  std::vector<ParameterInfo> params_;
};

// A plate of constant reflectance over [-extent, extent]^2, optionally split
// at the line a x + b y = c into dark (a x + b y < c) and `reflectance`.
class HalfPlaneTestTarget : public TargetModel {
 public:
  HalfPlaneTestTarget(double reflectance, double extent, Eigen::Vector3d line = Eigen::Vector3d(0, 0, -1))
      : reflectance_(reflectance), extent_(extent), line_(line) {}
  std::string Name() const override { return "half_plane_test"; }
  const std::vector<ControlPoint>& ControlPoints() const override { return points_; }
  Eigen::Vector4d PlateExtent() const override { return Eigen::Vector4d(-extent_, extent_, -extent_, extent_); }
  double Reflectance(double x, double y) const override {
    if (std::abs(x) > extent_ || std::abs(y) > extent_) return -1.0;
    return line_.x() * x + line_.y() * y < line_.z() ? 0.0 : reflectance_;
  }
  Detection Detect(const GrayImage&) const override { return Detection(); }

 private:
  double reflectance_, extent_;
  Eigen::Vector3d line_;
  std::vector<ControlPoint> points_;
};

}  // namespace robocal::testing
