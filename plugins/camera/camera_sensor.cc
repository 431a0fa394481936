#include "camera_sensor.h"

#include "robocal/status.h"

namespace robocal::camera {

bool CameraSensor::StartValues(const std::map<std::string, double>& given,
                               std::vector<double>* values, std::string* error) const {
  std::map<std::string, double> derived;
  if (config_.image_width > 0) derived["cx"] = 0.5 * config_.image_width;
  if (config_.image_height > 0) derived["cy"] = 0.5 * config_.image_height;
  return StartValuesFrom(given, derived, {"c", "sx", "sy", "cx", "cy"}, values, error);
}

bool CameraSensor::Project(const double* intrinsics, const Eigen::Vector3d& p_s,
                           Eigen::Vector2d* pixel, Eigen::Matrix<double, 2, 3>* d_pixel_d_point,
                           Eigen::Matrix<double, 2, Eigen::Dynamic>* d_pixel_d_intrinsics) const {
  ROBOCAL_CHECK(intrinsics != nullptr && pixel != nullptr, "camera: null argument to Project");
  return config_.distortion->project(intrinsics, p_s, pixel, d_pixel_d_point, d_pixel_d_intrinsics);
}

bool CameraSensor::Unproject(const double* intrinsics, const Eigen::Vector2d& pixel,
                             Eigen::Vector3d* ray_s) const {
  ROBOCAL_CHECK(intrinsics != nullptr && ray_s != nullptr, "camera: null argument to Unproject");
  return config_.distortion->unproject(intrinsics, pixel, ray_s);
}

}  // namespace robocal::camera
