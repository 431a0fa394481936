#include "camera_sensor.h"

#include "camera_model.h"
#include "division_distortion.h"
#include "polynomial_distortion.h"
#include "robocal/status.h"

namespace robocal::camera {

bool CameraSensor::StartValues(const std::map<std::string, double>& given,
                               std::vector<double>* values, std::string* error) const {
  values->clear();
  for (const ParameterInfo& info : Parameters()) {
    const auto found = given.find(info.name);
    if (found != given.end()) {
      values->push_back(found->second);
    } else if (info.name == "cx" && config_.image_width > 0) {
      values->push_back(0.5 * config_.image_width);
    } else if (info.name == "cy" && config_.image_height > 0) {
      values->push_back(0.5 * config_.image_height);
    } else if (info.name == "c" || info.name == "sx" || info.name == "sy" || info.name == "cx" ||
               info.name == "cy") {
      if (error != nullptr) {
        *error = "sensor.start." + info.name + ": expected a start value (from the data sheet" +
                 (info.name == "cx" || info.name == "cy" ? ", or sensor.image_size_px" : "") + ")";
      }
      return false;
    } else {
      values->push_back(0.0);
    }
  }
  return true;
}

bool CameraSensor::Project(const double* intrinsics, const Eigen::Vector3d& p_s,
                           Eigen::Vector2d* pixel, Eigen::Matrix<double, 2, 3>* d_pixel_d_point,
                           Eigen::Matrix<double, 2, Eigen::Dynamic>* d_pixel_d_intrinsics) const {
  ROBOCAL_CHECK(intrinsics != nullptr && pixel != nullptr, "camera: null argument to Project");
  switch (config_.distortion) {
    case DistortionKind::kDivision:
      return ProjectToPixel<DivisionDistortion>(intrinsics, p_s, pixel, d_pixel_d_point,
                                                d_pixel_d_intrinsics);
    case DistortionKind::kPolynomial:
      return ProjectToPixel<PolynomialDistortion>(intrinsics, p_s, pixel, d_pixel_d_point,
                                                  d_pixel_d_intrinsics);
  }
  return false;
}

bool CameraSensor::Unproject(const double* intrinsics, const Eigen::Vector2d& pixel,
                             Eigen::Vector3d* ray_s) const {
  ROBOCAL_CHECK(intrinsics != nullptr && ray_s != nullptr, "camera: null argument to Unproject");
  switch (config_.distortion) {
    case DistortionKind::kDivision:
      return RayFromPixel<DivisionDistortion>(intrinsics, pixel, ray_s);
    case DistortionKind::kPolynomial:
      return RayFromPixel<PolynomialDistortion>(intrinsics, pixel, ray_s);
  }
  return false;
}

}  // namespace robocal::camera
