// Test-only plugin whose name does not match its file name
// (librobocal_misnamed.so announces "camera"): the host must refuse it rather
// than let it shadow the real camera plugin.
#include "robocal/plugin_abi.h"

namespace {
robocal::SensorModel* Create(const std::string&, std::string* error) {
  *error = "misnamed: must never be called";
  return nullptr;
}
}  // namespace

ROBOCAL_DEFINE_SENSOR_PLUGIN("camera", "0.0.1", "test plugin with a wrong name", &Create)
