// The camera sensor: robocal::ProjectiveSensor for the HALCON-style perspective
// camera with one of the distortion models of DistortionModels()
// (camera_model.h, distortion_models.h, docs/camera-models.md).
#pragma once

#include <string>
#include <vector>

#include "camera_config.h"
#include "distortion_models.h"
#include "robocal/sensor_model.h"

namespace robocal::camera {

class CameraSensor final : public ProjectiveSensor {
 public:
  // config.distortion is set (ParseCameraConfig always sets it).
  explicit CameraSensor(const CameraConfig& config) : config_(config) {}

  std::string Name() const override { return "camera"; }
  std::string DistortionModel() const override { return config_.distortion->name; }
  const std::vector<ParameterInfo>& Parameters() const override {
    return config_.distortion->parameters;
  }
  // Start values (paper Section 5.4): the principal point defaults to the
  // image centre, the distortion to 0 (no distortion); the focal length and
  // the pixel size must be given (from the data sheet): a zero c or s would
  // make every ray undefined.
  bool StartValues(const std::map<std::string, double>& given, std::vector<double>* values,
                   std::string* error) const override;
  int ImageWidth() const override { return config_.image_width; }
  int ImageHeight() const override { return config_.image_height; }

  // Eqs. (15)-(18) with exact Jacobians (the model's ProjectToPixel, camera_model.h).
  bool Project(const double* intrinsics, const Eigen::Vector3d& p_s, Eigen::Vector2d* pixel,
               Eigen::Matrix<double, 2, 3>* d_pixel_d_point,
               Eigen::Matrix<double, 2, Eigen::Dynamic>* d_pixel_d_intrinsics) const override;

  // The ray with z = 1 (the model's RayFromPixel, camera_model.h).
  bool Unproject(const double* intrinsics, const Eigen::Vector2d& pixel,
                 Eigen::Vector3d* ray_s) const override;

 private:
  CameraConfig config_;
};

}  // namespace robocal::camera
