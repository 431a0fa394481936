// The structured-light (3D) sensor: robocal::SensorModel for a sensor that
// measures 3D points p_s directly in its own frame s (paper Section 6; e.g. a
// Zivid or a sheet-of-light sensor).
//
// It has no interior orientation to estimate: Parameters() is empty and the
// observations enter the Gauss-Helmert adjustment (paper eq. 28) as points,
// not pixels. So IsProjective() is false and Project / Unproject always
// return false: there is no image projection to evaluate. (A depth-scale
// parameter could be added here once the Gauss-Helmert adjustment exists to
// estimate it; it is not modelled now.)
//
// Config: the dataset's "sensor" object, e.g.
//   {"plugin": "structured_light", "image_size_px": [1944, 1200]}
// "image_size_px" is optional (the resolution of the sensor's camera, for
// reports); "distortion" must be absent or "none".
#pragma once

#include <string>
#include <vector>

#include "robocal/sensor_model.h"
#include "robocal/status.h"

namespace robocal::structured_light {

struct StructuredLightConfig {
  int image_width = 0;   // px, 0 when not given
  int image_height = 0;  // px, 0 when not given
};

// Parses and validates the "sensor" JSON text; errors name the field.
StatusOr<StructuredLightConfig> ParseStructuredLightConfig(const std::string& sensor_json);

class StructuredLightSensor final : public SensorModel {
 public:
  explicit StructuredLightSensor(const StructuredLightConfig& config) : config_(config) {}

  std::string Name() const override { return "structured_light"; }
  bool IsProjective() const override { return false; }
  const std::vector<ParameterInfo>& Parameters() const override;
  int ImageWidth() const override { return config_.image_width; }
  int ImageHeight() const override { return config_.image_height; }

  // Always false: a 3D sensor observes p_s itself, there is no pixel.
  bool Project(const double* intrinsics, const Eigen::Vector3d& p_s, Eigen::Vector2d* pixel,
               Eigen::Matrix<double, 2, 3>* d_pixel_d_point,
               Eigen::Matrix<double, 2, Eigen::Dynamic>* d_pixel_d_intrinsics) const override;
  // Always false, for the same reason.
  bool Unproject(const double* intrinsics, const Eigen::Vector2d& pixel,
                 Eigen::Vector3d* ray_s) const override;

 private:
  StructuredLightConfig config_;
};

}  // namespace robocal::structured_light
