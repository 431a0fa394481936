// Test helpers for the image renderer and the image targets: a minimal
// pinhole ProjectiveSensor and simple analytic targets with exact truth.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "robocal/pinhole_sensor.h"
#include "robocal/sensor_model.h"
#include "robocal/target_model.h"

namespace robocal::testing {

// The pinhole camera of the renderer tests (robocal/pinhole_sensor.h).
using PinholeTestCamera = PinholeSensor;

// A plate of constant reflectance over [-extent, extent]^2, optionally split
// at the line a x + b y = c into dark (a x + b y < c) and `reflectance`.
class HalfPlaneTestTarget : public PointTarget {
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
