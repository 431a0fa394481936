// Entry point of the structured-light 3D sensor plugin (structured_light_sensor.h).
#include <string>

#include "robocal/plugin_abi.h"
#include "structured_light_sensor.h"

ROBOCAL_DEFINE_SENSOR_PLUGIN_FROM_CONFIG(
    "structured_light", "1.0.0",
    "3D sensor observing points in its own frame (depth scale and offset, per-point precision)",
    robocal::structured_light::StructuredLightSensor,
    &robocal::structured_light::ParseStructuredLightConfig)
