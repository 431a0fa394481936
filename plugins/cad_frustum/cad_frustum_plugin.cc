// Placeholder entry point of the cad_frustum plugin; its real function arrives with its issue.
#include "robocal/plugin_abi.h"

namespace {
robocal::TargetModel* Create(const std::string&, const std::string&, std::string* error) {
  *error = "cad_frustum: not implemented yet";
  return nullptr;
}
}  // namespace

ROBOCAL_DEFINE_TARGET_PLUGIN("cad_frustum", "0.1.0", "cad_frustum (placeholder)", &Create)
