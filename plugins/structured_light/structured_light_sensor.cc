#include "structured_light_sensor.h"

#include <nlohmann/json.hpp>

namespace robocal::structured_light {

StatusOr<StructuredLightConfig> ParseStructuredLightConfig(const std::string& sensor_json) {
  const nlohmann::json sensor =
      nlohmann::json::parse(sensor_json, nullptr, /*allow_exceptions=*/false);
  if (sensor.is_discarded() || !sensor.is_object()) {
    return Status::Error("sensor: expected a JSON object");
  }
  if (const auto plugin = sensor.find("plugin"); plugin != sensor.end()) {
    if (!plugin->is_string() || plugin->get<std::string>() != "structured_light") {
      return Status::Error("sensor.plugin: expected \"structured_light\", got " + plugin->dump());
    }
  }
  if (const auto distortion = sensor.find("distortion"); distortion != sensor.end()) {
    if (!distortion->is_string() || distortion->get<std::string>() != "none") {
      return Status::Error(
          "sensor.distortion: expected \"none\" or no entry (a 3D sensor has no distortion "
          "model), got " + distortion->dump());
    }
  }
  StructuredLightConfig config;
  if (const auto size = sensor.find("image_size_px"); size != sensor.end()) {
    const auto positive_integer = [](const nlohmann::json& value) {
      return value.is_number_integer() && value.get<long long>() > 0 &&
             value.get<long long>() <= 1000000;
    };
    if (!size->is_array() || size->size() != 2 || !positive_integer((*size)[0]) ||
        !positive_integer((*size)[1])) {
      return Status::Error(
          "sensor.image_size_px: expected [width, height] in pixels, two integers in "
          "1..1000000, got " + size->dump());
    }
    config.image_width = (*size)[0].get<int>();
    config.image_height = (*size)[1].get<int>();
  }
  return config;
}

const std::vector<ParameterInfo>& StructuredLightSensor::Parameters() const {
  static const std::vector<ParameterInfo> kNone;
  return kNone;
}

bool StructuredLightSensor::Project(const double*, const Eigen::Vector3d&, Eigen::Vector2d*,
                                    Eigen::Matrix<double, 2, 3>*,
                                    Eigen::Matrix<double, 2, Eigen::Dynamic>*) const {
  return false;
}

bool StructuredLightSensor::Unproject(const double*, const Eigen::Vector2d&,
                                      Eigen::Vector3d*) const {
  return false;
}

}  // namespace robocal::structured_light
