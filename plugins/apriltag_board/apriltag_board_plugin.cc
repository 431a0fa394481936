// Placeholder entry point of the apriltag_board plugin; its real function arrives with its issue.
#include "robocal/plugin_abi.h"

namespace {
robocal::TargetModel* Create(const std::string&, const std::string&, std::string* error) {
  *error = "apriltag_board: not implemented yet";
  return nullptr;
}
}  // namespace

ROBOCAL_DEFINE_TARGET_PLUGIN("apriltag_board", "0.1.0", "apriltag_board (placeholder)", &Create)
