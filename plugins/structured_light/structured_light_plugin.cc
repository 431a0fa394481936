// Entry point of the structured-light 3D sensor plugin (structured_light_sensor.h).
#include <string>

#include "robocal/plugin_abi.h"
#include "structured_light_sensor.h"

namespace {

// Factory: validates the dataset's "sensor" object; null with *error set on
// bad input (robocal::CreateSensorFromConfig).
robocal::SensorModel* CreateStructuredLight(const std::string& config_json, std::string* error) {
  return robocal::CreateSensorFromConfig<robocal::structured_light::StructuredLightSensor>(
      "structured_light", &robocal::structured_light::ParseStructuredLightConfig, config_json, error);
}

}  // namespace

ROBOCAL_DEFINE_SENSOR_PLUGIN("structured_light", "1.0.0",
                             "3D sensor observing points in its own frame (depth scale and offset, per-point precision)",
                             &CreateStructuredLight)
