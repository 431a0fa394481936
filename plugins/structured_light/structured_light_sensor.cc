#include "structured_light_sensor.h"

#include <cmath>

#include <nlohmann/json.hpp>

#include "json_node.h"

namespace robocal::structured_light {
namespace {

// A positive finite number at `key` of `object`, or an error naming `path`.
Status ReadPositive(const nlohmann::json& object, const char* key, const std::string& path,
                    double* value) {
  const auto found = object.find(key);
  if (found == object.end()) return Status::Ok();
  if (!found->is_number() || !(found->get<double>() > 0.0) || !std::isfinite(found->get<double>())) {
    return Status::Error(path + key + ": expected a positive number, got " + found->dump());
  }
  *value = found->get<double>();
  return Status::Ok();
}

}  // namespace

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
  if (const auto precision = sensor.find("precision"); precision != sensor.end()) {
    if (!precision->is_object()) {
      return Status::Error("sensor.precision: expected an object, got " + precision->dump());
    }
    const std::string model = precision->value("model", "isotropic");
    if (model == "along_ray") {
      config.precision = PrecisionModel::kAlongRay;
    } else if (model != "isotropic") {
      return Status::Error("sensor.precision.model: expected \"isotropic\" or \"along_ray\", got \"" +
                           model + "\"");
    }
    double sigma_mm = config.sigma_m * 1e3;
    ROBOCAL_RETURN_IF_ERROR(ReadPositive(*precision, "sigma_mm", "sensor.precision.", &sigma_mm));
    config.sigma_m = sigma_mm * 1e-3;
    ROBOCAL_RETURN_IF_ERROR(ReadPositive(*precision, "lateral_fraction", "sensor.precision.",
                                         &config.lateral_fraction));
  }
  if (const auto range = sensor.find("working_range_m"); range != sensor.end()) {
    if (!range->is_array() || range->size() != 2 || !(*range)[0].is_number() ||
        !(*range)[1].is_number() || !((*range)[0].get<double>() > 0.0) ||
        !((*range)[1].get<double>() > (*range)[0].get<double>())) {
      return Status::Error("sensor.working_range_m: expected [near, far] in metres with "
                           "0 < near < far, got " + range->dump());
    }
    config.min_range_m = (*range)[0].get<double>();
    config.max_range_m = (*range)[1].get<double>();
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
  const double sigma_ray = sigma * z * z;  // (z / 1 m)^2
  const double sigma_lateral = config_.lateral_fraction * sigma_ray;
  const Eigen::Matrix3d along = u * u.transpose();
  return sigma_lateral * sigma_lateral * (Eigen::Matrix3d::Identity() - along) +
         sigma_ray * sigma_ray * along;
}

}  // namespace robocal::structured_light
