// Placeholder entry point of the structured_light plugin; its real function arrives with its issue.
#include "robocal/plugin_abi.h"

namespace {
robocal::SensorModel* Create(const std::string&, std::string* error) {
  *error = "structured_light: not implemented yet";
  return nullptr;
}
}  // namespace

ROBOCAL_DEFINE_SENSOR_PLUGIN("structured_light", "0.1.0", "structured_light (placeholder)", &Create)
