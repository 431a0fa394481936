// The sensor interfaces that sensor plugins implement (docs/plugins.md), one
// per kind of observation:
//   ProjectiveSensor  a camera: observations are pixels l = pi(p_s, i)
//                     (paper eqs. 15-18), Gauss-Markov adjustment (Section 5);
//   PointSensor       a 3D sensor: observations are points m in its frame s,
//                     p_s = g(m, i) with optional interior parameters (depth
//                     scale/offset) and a per-point precision, Gauss-Helmert
//                     adjustment (Section 6).
// A plugin's factory returns a SensorModel; the host asks for the kind it
// needs with AsProjective() / AsPoint() (virtual, so that it works across
// dlopen(RTLD_LOCAL) without RTTI).
//
// The interfaces cross a dlopen boundary, so they use doubles, Eigen and std
// types only: no templates, no Ceres types. A plugin may use autodiff inside.
//
// Invariants every sensor must satisfy (tested for each plugin):
//   projective: Unproject(Project(p_s)) is parallel to p_s for every p_s in
//               front of it; the Jacobians of Project agree with central
//               differences;
//   point:      CorrectPoint(m, i0) = m at the null interior parameters i0;
//               its Jacobians agree with central differences; every
//               PointCovariance is symmetric positive definite.
#pragma once

#include <map>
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

class ProjectiveSensor;
class PointSensor;

class SensorModel {
 public:
  virtual ~SensorModel() = default;
  // Plugin name and, for cameras, the distortion model ("division", "polynomial").
  virtual std::string Name() const = 0;
  virtual std::string DistortionModel() const { return ""; }
  // Interior orientation parameters in their fixed order.
  virtual const std::vector<ParameterInfo>& Parameters() const = 0;
  int NumParameters() const { return static_cast<int>(Parameters().size()); }

  // Start values x^(0) of the interior orientation (paper Section 5.4):
  // `given` holds the values the dataset gives by name; the sensor fills in
  // what it can derive itself (e.g. the principal point at the image centre)
  // and zero-effect values, in Parameters() order. False, with *error naming
  // the parameter and what is expected, when a value must be given (e.g. a
  // focal length from the data sheet).
  virtual bool StartValues(const std::map<std::string, double>& given,
                           std::vector<double>* values, std::string* error) const;

  // The kind-specific interface, or null.
  virtual const ProjectiveSensor* AsProjective() const { return nullptr; }
  virtual const PointSensor* AsPoint() const { return nullptr; }
  bool IsProjective() const { return AsProjective() != nullptr; }

 protected:
  // The rule StartValues implementations share: each parameter from `given`,
  // else from `derived` (e.g. cx -> the image centre), else an error naming
  // it when it is in `required` ("sensor.start.c: expected a start value
  // (from the data sheet)"), else 0, its zero-effect value.
  bool StartValuesFrom(const std::map<std::string, double>& given,
                       const std::map<std::string, double>& derived,
                       const std::vector<std::string>& required, std::vector<double>* values,
                       std::string* error) const;
};

class ProjectiveSensor : public SensorModel {
 public:
  const ProjectiveSensor* AsProjective() const final { return this; }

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

class PointSensor : public SensorModel {
 public:
  const PointSensor* AsPoint() const final { return this; }

  // The corrected point p_s = g(m, i) of a measured point m (both in s, m);
  // e.g. depth scale and offset along the viewing ray. Either Jacobian may be
  // null; d_point_d_intrinsics is 3 x NumParameters().
  virtual void CorrectPoint(const double* intrinsics, const Eigen::Vector3d& measured,
                            Eigen::Vector3d* p_s, Eigen::Matrix3d* d_point_d_measured,
                            Eigen::Matrix<double, 3, Eigen::Dynamic>* d_point_d_intrinsics) const = 0;

  // Covariance of a measured point in s (m^2): the sensor's precision, e.g.
  // isotropic sigma^2 I, or sigma(z)^2 along the viewing ray.
  virtual Eigen::Matrix3d PointCovariance(const Eigen::Vector3d& measured) const = 0;

  // Working range of the sensor along its z axis (m), for simulation and checks.
  virtual double MinRange() const { return 0.0; }
  virtual double MaxRange() const { return 0.0; }
};

// Ownership of `*sensor` as its projective / point interface; null (and
// *sensor untouched) when it is of the other kind.
std::unique_ptr<ProjectiveSensor> TakeProjective(std::unique_ptr<SensorModel>* sensor);
std::unique_ptr<PointSensor> TakePoint(std::unique_ptr<SensorModel>* sensor);

}  // namespace robocal
