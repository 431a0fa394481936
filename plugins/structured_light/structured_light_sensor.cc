#include "structured_light_sensor.h"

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
