// Entry point of the camera sensor plugin (docs/camera-models.md).
#include <string>

#include "camera_config.h"
#include "camera_sensor.h"
#include "robocal/plugin_abi.h"

namespace {

// Factory: validates the dataset's "sensor" object; null with *error set on
// bad input (robocal::CreateSensorFromConfig).
robocal::SensorModel* CreateCamera(const std::string& config_json, std::string* error) {
  return robocal::CreateSensorFromConfig<robocal::camera::CameraSensor>(
      "camera", &robocal::camera::ParseCameraConfig, config_json, error);
}

}  // namespace

ROBOCAL_DEFINE_SENSOR_PLUGIN("camera", "1.0.0",
                             "perspective camera, division or polynomial distortion (HALCON units)",
                             &CreateCamera)
