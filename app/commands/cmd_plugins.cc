// robocal plugins: lists every plugin on the search path with kind, name,
// version and file, and every refused file with the reason (docs/plugins.md).
#include <iomanip>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli_common.h"
#include "robocal/plugin_context.h"
#include "robocal/plugin_registry.h"

namespace robocal::cli {
namespace {

nlohmann::json PluginsAsJson(const PluginRegistry& registry) {
  nlohmann::json out;
  out["abi_version"] = kPluginAbiVersion;
  out["build_tag"] = HostBuildTag();
  out["search_path"] = registry.SearchPath();
  out["plugins"] = nlohmann::json::array();
  for (const PluginRecord& record : registry.Plugins()) {
    out["plugins"].push_back({{"kind", PluginKindName(record.kind)},
                              {"name", record.name},
                              {"version", record.version},
                              {"description", record.description},
                              {"file", record.file}});
  }
  out["refused"] = nlohmann::json::array();
  for (const auto& [file, reason] : registry.Rejected()) {
    out["refused"].push_back({{"file", file}, {"reason", reason}});
  }
  return out;
}

std::string PluginsAsTable(const PluginRegistry& registry) {
  std::ostringstream text;
  text << "robocal plugin ABI " << kPluginAbiVersion << ", build tag " << HostBuildTag() << "\n";
  text << "search path:";
  if (registry.SearchPath().empty()) text << " (no folder found)";
  text << "\n";
  for (const std::string& directory : registry.SearchPath()) text << "  " << directory << "\n";
  text << "\n" << std::left << std::setw(8) << "kind" << std::setw(20) << "name" << std::setw(10)
       << "version" << "file\n";
  for (const PluginRecord& record : registry.Plugins()) {
    text << std::setw(8) << PluginKindName(record.kind) << std::setw(20) << record.name
         << std::setw(10) << record.version << record.file << "\n";
  }
  if (registry.Plugins().empty()) text << "(none)\n";
  if (!registry.Rejected().empty()) {
    text << "\nrefused:\n";
    for (const auto& [file, reason] : registry.Rejected()) {
      text << "  " << file << "\n    " << reason << "\n";
    }
  }
  return text.str();
}

}  // namespace

void AddPluginsCommand(CLI::App& app) {
  CLI::App* command = app.add_subcommand(
      "plugins",
      "List the plugins found on the search path (ROBOCAL_PLUGIN_PATH, next to the executable, "
      "the build tree, the install prefix) with kind, name, version and file, and every refused "
      "file with the reason (e.g. an ABI mismatch).");
  auto json = std::make_shared<bool>(false);
  command->add_flag("--json", *json, "Print the list as JSON");
  command->callback([json] {
    const PluginRegistry& registry = GlobalPluginRegistry();
    if (*json) {
      std::cout << PluginsAsJson(registry).dump(2) << "\n";
    } else {
      std::cout << PluginsAsTable(registry);
    }
  });
}

}  // namespace robocal::cli
