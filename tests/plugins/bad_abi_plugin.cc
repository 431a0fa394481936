// Test-only plugin whose entry point claims the next ABI version: the host
// must refuse it after reading abi_version and nothing else.
#include "robocal/plugin_abi.h"

namespace {
robocal::TargetModel* Create(const std::string&, const std::string&, std::string* error) {
  *error = "bad_abi: must never be called";
  return nullptr;
}
}  // namespace

ROBOCAL_PLUGIN_EXPORT const robocal::PluginInfo* robocal_plugin_entry(void) {
  static const robocal::PluginInfo info{robocal::kPluginAbiVersion + 1,
                                        ROBOCAL_PLUGIN_BUILD_TAG,
                                        robocal::PluginKind::kTarget,
                                        "bad_abi",
                                        "0.0.1",
                                        "test plugin with a future ABI number",
                                        nullptr,
                                        &Create};
  return &info;
}
