// Entry point of the camera sensor plugin (docs/camera-models.md).
#include <exception>
#include <string>

#include "camera_config.h"
#include "camera_sensor.h"
#include "robocal/plugin_abi.h"

namespace {

// Factory: validates the dataset's "sensor" object; null with *error set on
// bad input. Never lets an exception cross the dlopen boundary.
robocal::SensorModel* CreateCamera(const std::string& config_json, std::string* error) {
  try {
    robocal::StatusOr<robocal::camera::CameraConfig> config =
        robocal::camera::ParseCameraConfig(config_json);
    if (!config.ok()) {
      if (error != nullptr) *error = config.message();
      return nullptr;
    }
    return new robocal::camera::CameraSensor(*config);
  } catch (const std::exception& e) {
    if (error != nullptr) *error = std::string("camera: ") + e.what();
    return nullptr;
  }
}

}  // namespace

ROBOCAL_DEFINE_SENSOR_PLUGIN("camera", "1.0.0",
                             "perspective camera, division or polynomial distortion (HALCON units)",
                             &CreateCamera)
