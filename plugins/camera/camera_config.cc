#include "camera_config.h"

#include <algorithm>
#include <vector>

#include <nlohmann/json.hpp>

#include "distortion_models.h"
#include "json_node.h"

namespace robocal::camera {
namespace {

using internal::JsonNode;

constexpr const char* kImageSizeExpectation =
    "[width, height] in pixels, two integers in 1..1000000";

}  // namespace

StatusOr<CameraConfig> ParseCameraConfig(const std::string& sensor_json) {
  const nlohmann::json document =
      nlohmann::json::parse(sensor_json, nullptr, /*allow_exceptions=*/false);
  static const std::string kNoFile;  // the host names the file; messages start at "sensor"
  const JsonNode sensor = JsonNode::At(document, "sensor", kNoFile);
  if (!sensor.IsObject()) return sensor.Error("expected a JSON object");
  CameraConfig config;

  std::string text;
  if (sensor.Has("plugin")) {
    ROBOCAL_RETURN_IF_ERROR(sensor.Field("plugin").ReadChoice({"camera"}, &text));
  }
  ROBOCAL_RETURN_IF_ERROR(sensor.Field("distortion").ReadChoice(DistortionModelNames(), &text));
  config.distortion = FindDistortionModel(text);

  std::vector<int> size;
  ROBOCAL_RETURN_IF_ERROR(
      sensor.Field("image_size_px").ReadIntArray(2, 1, 1000000, kImageSizeExpectation, &size));
  config.image_width = size[0];
  config.image_height = size[1];

  // Start values are the host's to read; the plugin checks that each names a
  // parameter of the chosen model (a K1 start value for a division camera is
  // a mistake, not a setting to ignore).
  if (const JsonNode start = sensor.Field("start"); start.Exists()) {
    if (!start.IsObject()) return start.Expected("an object of start values by parameter name");
    const std::vector<ParameterInfo>& parameters = config.distortion->parameters;
    std::vector<std::string> names;
    for (const ParameterInfo& parameter : parameters) names.push_back(parameter.name);
    for (const auto& item : start.Value().items()) {
      if (std::find(names.begin(), names.end(), item.key()) == names.end()) {
        return start.Field(item.key())
            .Error("not a parameter of the " + config.distortion->name +
                   " model; expected one of " + internal::JoinNames(names));
      }
    }
  }
  return config;
}

}  // namespace robocal::camera
