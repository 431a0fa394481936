#include "camera_config.h"

#include <algorithm>
#include <vector>

#include <nlohmann/json.hpp>

#include "camera_parameters.h"

namespace robocal::camera {
namespace {

constexpr const char* kAllowedDistortions = "one of \"division\", \"polynomial\"";
constexpr const char* kImageSizeExpectation =
    "expected [width, height] in pixels, two integers in 1..1000000";

}  // namespace

StatusOr<CameraConfig> ParseCameraConfig(const std::string& sensor_json) {
  const nlohmann::json sensor =
      nlohmann::json::parse(sensor_json, nullptr, /*allow_exceptions=*/false);
  if (sensor.is_discarded() || !sensor.is_object()) {
    return Status::Error("sensor: expected a JSON object");
  }
  CameraConfig config;

  if (const auto plugin = sensor.find("plugin"); plugin != sensor.end()) {
    if (!plugin->is_string() || plugin->get<std::string>() != "camera") {
      return Status::Error("sensor.plugin: expected \"camera\", got " + plugin->dump());
    }
  }

  const auto distortion = sensor.find("distortion");
  if (distortion == sensor.end()) {
    return Status::Error(std::string("sensor.distortion: missing; expected ") +
                         kAllowedDistortions);
  }
  if (distortion->is_string() && distortion->get<std::string>() == "division") {
    config.distortion = DistortionKind::kDivision;
  } else if (distortion->is_string() && distortion->get<std::string>() == "polynomial") {
    config.distortion = DistortionKind::kPolynomial;
  } else {
    return Status::Error(std::string("sensor.distortion: expected ") + kAllowedDistortions +
                         ", got " + distortion->dump());
  }

  const auto size = sensor.find("image_size_px");
  if (size == sensor.end()) {
    return Status::Error(std::string("sensor.image_size_px: missing; ") + kImageSizeExpectation);
  }
  const auto positive_integer = [](const nlohmann::json& value) {
    return value.is_number_integer() && value.get<long long>() > 0 &&
           value.get<long long>() <= 1000000;
  };
  if (!size->is_array() || size->size() != 2 || !positive_integer((*size)[0]) ||
      !positive_integer((*size)[1])) {
    return Status::Error(std::string("sensor.image_size_px: ") + kImageSizeExpectation + ", got " +
                         size->dump());
  }
  config.image_width = (*size)[0].get<int>();
  config.image_height = (*size)[1].get<int>();

  // Start values are the host's to read; the plugin checks that each names a
  // parameter of the chosen model (a K1 start value for a division camera is
  // a mistake, not a setting to ignore).
  if (const auto start = sensor.find("start"); start != sensor.end()) {
    if (!start->is_object()) {
      return Status::Error(
          "sensor.start: expected an object of start values by parameter name, got " +
          start->dump());
    }
    const std::vector<ParameterInfo>& parameters = CameraParameters(config.distortion);
    for (const auto& item : start->items()) {
      const bool known = std::any_of(parameters.begin(), parameters.end(),
                                     [&](const ParameterInfo& p) { return p.name == item.key(); });
      if (!known) {
        std::string names;
        for (const ParameterInfo& parameter : parameters) {
          names += (names.empty() ? "" : ", ") + parameter.name;
        }
        return Status::Error("sensor.start." + item.key() + ": not a parameter of the " +
                             DistortionName(config.distortion) + " model; expected one of " +
                             names);
      }
    }
  }
  return config;
}

}  // namespace robocal::camera
