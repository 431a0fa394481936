// Test-only plugin built as a plugin of ABI 2 (before sensors and targets
// were split by kind) would have been: its entry point reports abi_version 2.
// The host must refuse it with a message naming both numbers, after reading
// abi_version and nothing else.
#include "robocal/plugin_abi.h"

namespace {
constexpr std::uint32_t kPreviousAbiVersion = 2;
static_assert(kPreviousAbiVersion < robocal::kPluginAbiVersion, "the old ABI is older");

robocal::SensorModel* Create(const std::string&, std::string* error) {
  *error = "old_abi: must never be called";
  return nullptr;
}
}  // namespace

ROBOCAL_PLUGIN_EXPORT const robocal::PluginInfo* robocal_plugin_entry(void) {
  static const robocal::PluginInfo info{kPreviousAbiVersion,
                                        ROBOCAL_PLUGIN_BUILD_TAG,
                                        robocal::PluginKind::kSensor,
                                        "old_abi",
                                        "0.0.1",
                                        "test plugin of the previous ABI (2)",
                                        &Create,
                                        nullptr};
  return &info;
}
