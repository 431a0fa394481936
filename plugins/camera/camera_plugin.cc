// Placeholder entry point of the camera plugin; its real function arrives with its issue.
#include "robocal/plugin_abi.h"

namespace {
robocal::SensorModel* Create(const std::string&, std::string* error) {
  *error = "camera: not implemented yet";
  return nullptr;
}
}  // namespace

ROBOCAL_DEFINE_SENSOR_PLUGIN("camera", "0.1.0", "camera (placeholder)", &Create)
