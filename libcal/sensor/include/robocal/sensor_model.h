// The sensor interface that sensor plugins implement (docs/plugins.md).
//
// It crosses a dlopen boundary, so it uses doubles, Eigen and std types only:
// no templates, no Ceres types. A plugin may use autodiff inside.
//
// Invariants every projective sensor must satisfy (tested for each plugin):
//   Unproject(Project(p_s)) is parallel to p_s for every p_s in front of it;
//   the Jacobians of Project agree with central differences.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace robocal {

// One interior-orientation parameter, e.g. {"c", "m", false} or {"sy", "m/px", true}.
struct ParameterInfo {
  std::string name;
  std::string unit;
  bool fixed_by_default = false;
};

class SensorModel {
 public:
  virtual ~SensorModel() = default;

  // Plugin name and, for cameras, the distortion model ("division", "polynomial").
  virtual std::string Name() const = 0;
  virtual std::string DistortionModel() const { return ""; }

  // True for cameras (observations are pixels); false for 3D sensors
  // (observations are points in s).
  virtual bool IsProjective() const = 0;

  // Interior orientation parameters in their fixed order.
  virtual const std::vector<ParameterInfo>& Parameters() const = 0;
  int NumParameters() const { return static_cast<int>(Parameters().size()); }

  virtual int ImageWidth() const { return 0; }
  virtual int ImageHeight() const { return 0; }

  // p_i = pi(p_s, i), paper eqs. (15)-(18). Returns false when p_s is not in
  // front of the camera or the distortion cannot be inverted there. Either
  // Jacobian may be null; d_pixel_d_intrinsics is 2 x NumParameters().
  virtual bool Project(const double* intrinsics, const Eigen::Vector3d& p_s,
                       Eigen::Vector2d* pixel, Eigen::Matrix<double, 2, 3>* d_pixel_d_point,
                       Eigen::Matrix<double, 2, Eigen::Dynamic>* d_pixel_d_intrinsics) const = 0;

  // The ray through a pixel: a vector in s with z = 1 (so p_s = z * ray).
  virtual bool Unproject(const double* intrinsics, const Eigen::Vector2d& pixel,
                         Eigen::Vector3d* ray_s) const = 0;
};

}  // namespace robocal
