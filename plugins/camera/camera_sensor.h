// The camera sensor: robocal::SensorModel for the HALCON-style perspective
// camera with the division or the polynomial distortion model
// (camera_model.h, docs/camera-models.md).
#pragma once

#include <string>
#include <vector>

#include "camera_config.h"
#include "camera_parameters.h"
#include "robocal/sensor_model.h"

namespace robocal::camera {

class CameraSensor final : public SensorModel {
 public:
  explicit CameraSensor(const CameraConfig& config) : config_(config) {}

  std::string Name() const override { return "camera"; }
  std::string DistortionModel() const override { return DistortionName(config_.distortion); }
  bool IsProjective() const override { return true; }
  const std::vector<ParameterInfo>& Parameters() const override {
    return CameraParameters(config_.distortion);
  }
  int ImageWidth() const override { return config_.image_width; }
  int ImageHeight() const override { return config_.image_height; }

  // Eqs. (15)-(18) with exact Jacobians (ProjectToPixel in camera_model.h).
  bool Project(const double* intrinsics, const Eigen::Vector3d& p_s, Eigen::Vector2d* pixel,
               Eigen::Matrix<double, 2, 3>* d_pixel_d_point,
               Eigen::Matrix<double, 2, Eigen::Dynamic>* d_pixel_d_intrinsics) const override;

  // The ray with z = 1 (RayFromPixel in camera_model.h).
  bool Unproject(const double* intrinsics, const Eigen::Vector2d& pixel,
                 Eigen::Vector3d* ray_s) const override;

 private:
  CameraConfig config_;
};

}  // namespace robocal::camera
