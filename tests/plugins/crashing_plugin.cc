// Test-only plugin that crashes in its entry point (SIGSEGV), as a broken
// third-party plugin would: a command that does not use it must not load it,
// and `robocal plugins` must report it instead of dying
// (tests/cli/plugins_on_demand.sh).
#include <csignal>

#include "robocal/plugin_abi.h"

extern "C" ROBOCAL_PLUGIN_EXPORT const robocal::PluginInfo* robocal_plugin_entry(void) {
  std::raise(SIGSEGV);
  return nullptr;
}
