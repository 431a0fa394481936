// Placeholder entry point of the halcon_circles plugin; its real function arrives with its issue.
#include "robocal/plugin_abi.h"

namespace {
robocal::TargetModel* Create(const std::string&, const std::string&, std::string* error) {
  *error = "halcon_circles: not implemented yet";
  return nullptr;
}
}  // namespace

ROBOCAL_DEFINE_TARGET_PLUGIN("halcon_circles", "0.1.0", "halcon_circles (placeholder)", &Create)
