// Entry point of the structured-light 3D sensor plugin (structured_light_sensor.h).
#include <exception>
#include <string>

#include "robocal/plugin_abi.h"
#include "structured_light_sensor.h"

namespace {

// Factory: validates the dataset's "sensor" object; null with *error set on
// bad input. Never lets an exception cross the dlopen boundary.
robocal::SensorModel* CreateStructuredLight(const std::string& config_json, std::string* error) {
  try {
    robocal::StatusOr<robocal::structured_light::StructuredLightConfig> config =
        robocal::structured_light::ParseStructuredLightConfig(config_json);
    if (!config.ok()) {
      if (error != nullptr) *error = config.message();
      return nullptr;
    }
    return new robocal::structured_light::StructuredLightSensor(*config);
  } catch (const std::exception& e) {
    if (error != nullptr) *error = std::string("structured_light: ") + e.what();
    return nullptr;
  }
}

}  // namespace

ROBOCAL_DEFINE_SENSOR_PLUGIN("structured_light", "1.0.0",
                             "3D sensor observing points in its own frame, no interior orientation",
                             &CreateStructuredLight)
