// The structured-light (3D) sensor: a robocal::PointSensor that measures 3D
// points m directly in its own frame s (paper Section 6; e.g. a Zivid Two
// projector-camera sensor).
//
// Interior orientation (both fixed by default, docs/camera-models.md):
//   depth_scale  s  [1]   p_s = m (1 + s) + o m / |m|
//   depth_offset o  [m]   (a scale error and a constant offset along the ray)
// Precision of a measured point (PointCovariance), one of
//   "isotropic": C = sigma^2 I
//   "along_ray": C = sigma_lat^2 (I - u u^T) + sigma_ray(|m|)^2 u u^T,
//                u = m / |m|, sigma_ray(z) = sigma (z / z0)^2 (triangulation
//                error grows with the square of the distance; z = |m|, z0 =
//                reference_distance_m, default 1 m), sigma_lat =
//                lateral_fraction * sigma_ray.
//
// Config: the dataset's "sensor" object, e.g.
//   {"plugin": "structured_light", "image_size_px": [1944, 1200],
//    "precision": {"model": "along_ray", "sigma_mm": 0.1, "lateral_fraction": 0.1,
//                  "reference_distance_m": 0.7},
//    "working_range_m": [0.3, 1.2]}
// Every key but "plugin" is optional; "distortion" must be absent or "none".
#pragma once

#include <string>
#include <vector>

#include "robocal/sensor_model.h"
#include "robocal/status.h"

namespace robocal::structured_light {

enum class PrecisionModel { kIsotropic, kAlongRay };

struct StructuredLightConfig {
  int image_width = 0;   // px of the sensor's camera, for reports; 0 when not given
  int image_height = 0;
  PrecisionModel precision = PrecisionModel::kIsotropic;
  double sigma_m = 1e-4;           // isotropic sigma, or sigma_ray at reference_distance_m
  double reference_distance_m = 1.0;  // along_ray: z0 of sigma_ray(z) = sigma (z / z0)^2
  double lateral_fraction = 0.1;   // along_ray: sigma_lat / sigma_ray
  double min_range_m = 0.3;        // Zivid Two working range
  double max_range_m = 1.2;
};

// Parses and validates the "sensor" JSON text; errors name the field.
StatusOr<StructuredLightConfig> ParseStructuredLightConfig(const std::string& sensor_json);

class StructuredLightSensor final : public PointSensor {
 public:
  explicit StructuredLightSensor(const StructuredLightConfig& config) : config_(config) {}

  std::string Name() const override { return "structured_light"; }
  const std::vector<ParameterInfo>& Parameters() const override;
  int ImageWidth() const { return config_.image_width; }
  int ImageHeight() const { return config_.image_height; }

  void CorrectPoint(const double* intrinsics, const Eigen::Vector3d& measured,
                    Eigen::Vector3d* p_s, Eigen::Matrix3d* d_point_d_measured,
                    Eigen::Matrix<double, 3, Eigen::Dynamic>* d_point_d_intrinsics) const override;
  Eigen::Matrix3d PointCovariance(const Eigen::Vector3d& measured) const override;
  double MinRange() const override { return config_.min_range_m; }
  double MaxRange() const override { return config_.max_range_m; }

 private:
  StructuredLightConfig config_;
};

}  // namespace robocal::structured_light
