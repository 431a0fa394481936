// Entry point of the camera sensor plugin (docs/camera-models.md).
#include <string>

#include "camera_config.h"
#include "camera_sensor.h"
#include "robocal/plugin_abi.h"

ROBOCAL_DEFINE_SENSOR_PLUGIN_FROM_CONFIG(
    "camera", "1.0.0", "perspective camera, division or polynomial distortion (HALCON units)",
    robocal::camera::CameraSensor, &robocal::camera::ParseCameraConfig)
