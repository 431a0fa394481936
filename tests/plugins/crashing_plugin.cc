// Test-only plugin that crashes in its entry point (SIGSEGV), as a broken
// third-party plugin would: a command that does not use it must not load it,
// and `robocal plugins` must report it instead of dying
// (tests/cli/plugins_on_demand.sh).
#include <csignal>

#include "robocal/plugin_abi.h"

extern "C" ROBOCAL_PLUGIN_EXPORT const robocal::PluginInfo* robocal_plugin_entry(void) {
  // The default action first: a sanitizer's SIGSEGV handler would otherwise
  // turn the crash into a report and exit status 1 (the sanitized tree,
  // docs/testing.md); the host must see a death by the signal either way.
  std::signal(SIGSEGV, SIG_DFL);
  std::raise(SIGSEGV);
  return nullptr;
}
