// A distortion-free pinhole camera in pixel units, for tests, benchmarks and
// rendering with exact truth. Intrinsics (f [px], cx [px], cy [px]):
//   p_i = f (x_s, y_s) / z_s + (cx, cy)      (eqs. 15 and 18 with c / s = f, no distortion)
// It is not a plugin: calibrations use the `camera` plugin's models.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "robocal/sensor_model.h"

namespace robocal {

class PinholeSensor : public ProjectiveSensor {
 public:
  // An image size of 0 means "not set" (ImageWidth()/ImageHeight() return 0).
  explicit PinholeSensor(int width = 0, int height = 0) : width_(width), height_(height) {}

  std::string Name() const override { return "pinhole"; }
  const std::vector<ParameterInfo>& Parameters() const override { return params_; }
  int ImageWidth() const override { return width_; }
  int ImageHeight() const override { return height_; }
  // f must be given; cx, cy default to the image centre when the size is set.
  bool StartValues(const std::map<std::string, double>& given, std::vector<double>* values,
                   std::string* error) const override {
    std::map<std::string, double> derived;
    if (width_ > 0 && height_ > 0) derived = {{"cx", 0.5 * width_}, {"cy", 0.5 * height_}};
    return StartValuesFrom(given, derived, {"f", "cx", "cy"}, values, error);
  }

  bool Project(const double* k, const Eigen::Vector3d& p_s, Eigen::Vector2d* pixel,
               Eigen::Matrix<double, 2, 3>* d_pixel_d_point,
               Eigen::Matrix<double, 2, Eigen::Dynamic>* d_pixel_d_intrinsics) const override {
    if (!(p_s.z() > 0.0)) return false;
    const double inv_z = 1.0 / p_s.z();
    const double x = p_s.x() * inv_z, y = p_s.y() * inv_z;
    *pixel = Eigen::Vector2d(k[0] * x + k[1], k[0] * y + k[2]);
    if (d_pixel_d_point) {
      *d_pixel_d_point << k[0] * inv_z, 0.0, -k[0] * x * inv_z,
                          0.0, k[0] * inv_z, -k[0] * y * inv_z;
    }
    if (d_pixel_d_intrinsics) {
      d_pixel_d_intrinsics->resize(2, 3);
      *d_pixel_d_intrinsics << x, 1.0, 0.0, y, 0.0, 1.0;
    }
    return true;
  }

  bool Unproject(const double* k, const Eigen::Vector2d& pixel, Eigen::Vector3d* ray_s) const override {
    *ray_s = Eigen::Vector3d((pixel.x() - k[1]) / k[0], (pixel.y() - k[2]) / k[0], 1.0);
    return true;
  }

 private:
  int width_, height_;
  std::vector<ParameterInfo> params_{{"f", "px", false}, {"cx", "px", false}, {"cy", "px", false}};
};

}  // namespace robocal
