#include "structured_light_sensor.h"

#include <cmath>

#include <nlohmann/json.hpp>

#include "json_node.h"

namespace robocal::structured_light {
StatusOr<StructuredLightConfig> ParseStructuredLightConfig(const std::string& sensor_json) {
  const nlohmann::json document =
      nlohmann::json::parse(sensor_json, nullptr, /*allow_exceptions=*/false);
  static const std::string kNoFile;  // the host names the file; messages start at "sensor"
  const internal::JsonNode sensor = internal::JsonNode::At(document, "sensor", kNoFile);
  if (!sensor.IsObject()) return sensor.Error("expected a JSON object");
  std::string text;
  if (sensor.Has("plugin")) {
    ROBOCAL_RETURN_IF_ERROR(sensor.Field("plugin").ReadChoice({"structured_light"}, &text));
  }
  if (sensor.Has("distortion") && !sensor.Field("distortion").ReadChoice({"none"}, &text).ok()) {
    return sensor.Field("distortion")
        .Expected("\"none\" or no entry (a 3D sensor has no distortion model)");
  }
  StructuredLightConfig config;
  if (sensor.Has("image_size_px")) {
    std::vector<int> size;
    ROBOCAL_RETURN_IF_ERROR(sensor.Field("image_size_px")
                                .ReadIntArray(2, 1, 1000000,
                                              "[width, height] in pixels, two integers in 1..1000000",
                                              &size));
    config.image_width = size[0];
    config.image_height = size[1];
  }
  if (sensor.Has("precision")) {
    const internal::JsonNode precision = sensor.Field("precision");
    ROBOCAL_RETURN_IF_ERROR(precision.ExpectObject(
        {"model", "sigma_mm", "lateral_fraction", "reference_distance_m"}));
    if (precision.Has("model")) {
      std::string model;
      ROBOCAL_RETURN_IF_ERROR(precision.Field("model").ReadChoice({"isotropic", "along_ray"}, &model));
      config.precision = model == "along_ray" ? PrecisionModel::kAlongRay : PrecisionModel::kIsotropic;
    }
    if (precision.Has("sigma_mm")) {
      double sigma_mm = 0.0;
      ROBOCAL_RETURN_IF_ERROR(precision.Field("sigma_mm").ReadPositiveNumber(&sigma_mm));
      config.sigma_m = sigma_mm * 1e-3;
    }
    if (precision.Has("lateral_fraction")) {
      ROBOCAL_RETURN_IF_ERROR(
          precision.Field("lateral_fraction").ReadPositiveNumber(&config.lateral_fraction));
    }
    if (precision.Has("reference_distance_m")) {
      ROBOCAL_RETURN_IF_ERROR(precision.Field("reference_distance_m")
                                  .ReadPositiveNumber(&config.reference_distance_m));
    }
  }
  if (sensor.Has("working_range_m")) {
    const internal::JsonNode range = sensor.Field("working_range_m");
    std::vector<double> near_far;
    ROBOCAL_RETURN_IF_ERROR(range.ReadNumberArray(2, &near_far));
    if (!(near_far[0] > 0.0 && near_far[1] > near_far[0])) {
      return range.Expected("[near, far] in metres with 0 < near < far");
    }
    config.min_range_m = near_far[0];
    config.max_range_m = near_far[1];
  }
  return config;
}

const std::vector<ParameterInfo>& StructuredLightSensor::Parameters() const {
  static const std::vector<ParameterInfo> kParameters = {{"depth_scale", "1", true},
                                                         {"depth_offset", "m", true}};
  return kParameters;
}

// p_s = m (1 + s) + o u,  u = m / |m|:
//   d p_s / d m = (1 + s) I + o (I - u u^T) / |m|,  d p_s / d s = m,  d p_s / d o = u.
void StructuredLightSensor::CorrectPoint(
    const double* intrinsics, const Eigen::Vector3d& measured, Eigen::Vector3d* p_s,
    Eigen::Matrix3d* d_point_d_measured,
    Eigen::Matrix<double, 3, Eigen::Dynamic>* d_point_d_intrinsics) const {
  const double scale = intrinsics[0], offset = intrinsics[1];
  const double range = measured.norm();
  const Eigen::Vector3d u = range > 0.0 ? Eigen::Vector3d(measured / range) : Eigen::Vector3d::Zero();
  *p_s = measured * (1.0 + scale) + offset * u;
  if (d_point_d_measured != nullptr) {
    *d_point_d_measured = (1.0 + scale) * Eigen::Matrix3d::Identity();
    if (range > 0.0) {
      *d_point_d_measured += offset * (Eigen::Matrix3d::Identity() - u * u.transpose()) / range;
    }
  }
  if (d_point_d_intrinsics != nullptr) {
    d_point_d_intrinsics->resize(3, 2);
    d_point_d_intrinsics->col(0) = measured;
    d_point_d_intrinsics->col(1) = u;
  }
}

Eigen::Matrix3d StructuredLightSensor::PointCovariance(const Eigen::Vector3d& measured) const {
  const double sigma = config_.sigma_m;
  if (config_.precision == PrecisionModel::kIsotropic || !(measured.norm() > 0.0)) {
    return sigma * sigma * Eigen::Matrix3d::Identity();
  }
  const double z = measured.norm();
  const Eigen::Vector3d u = measured / z;
  const double relative = z / config_.reference_distance_m;
  const double sigma_ray = sigma * relative * relative;  // sigma (z / z0)^2
  const double sigma_lateral = config_.lateral_fraction * sigma_ray;
  const Eigen::Matrix3d along = u * u.transpose();
  return sigma_lateral * sigma_lateral * (Eigen::Matrix3d::Identity() - along) +
         sigma_ray * sigma_ray * along;
}

}  // namespace robocal::structured_light
