// Test-only plugin that claims to be built with other compiler and library
// versions: the host must refuse it by its build tag.
#include "robocal/plugin_abi.h"

namespace {
robocal::TargetModel* Create(const std::string&, const std::string&, std::string* error) {
  *error = "bad_build_tag: must never be called";
  return nullptr;
}
}  // namespace

ROBOCAL_PLUGIN_EXPORT const robocal::PluginInfo* robocal_plugin_entry(void) {
  static const robocal::PluginInfo info{robocal::kPluginAbiVersion,
                                        "gcc-1.0.0;eigen-3.0.0;ceres-1.0.0",
                                        robocal::PluginKind::kTarget,
                                        "bad_build_tag",
                                        "0.0.1",
                                        "test plugin with a foreign build tag",
                                        nullptr,
                                        &Create};
  return &info;
}
