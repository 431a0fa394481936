#include "robocal/sensor_kind_registry.h"

#include <filesystem>
#include <utility>

#include <nlohmann/json.hpp>

#include "robocal/file_io.h"
#include "robocal/share_files.h"

namespace robocal {
namespace {

std::vector<SensorKindEntry>& Registry() {
  static std::vector<SensorKindEntry> kinds;
  return kinds;
}

// The "format" string of a JSON file, "" when it has none.
std::string FormatOfFile(const std::string& path) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) return "";
  const StatusOr<std::string> text = ReadTextFile(path);
  if (!text.ok()) return "";
  const nlohmann::json root = nlohmann::json::parse(*text, nullptr, false);
  if (!root.is_object()) return "";
  const auto format = root.find("format");
  return format != root.end() && format->is_string() ? format->get<std::string>() : "";
}

}  // namespace

const std::vector<SensorKindEntry>& SensorKinds() { return Registry(); }

const SensorKindEntry* FindSensorKindOfDataset(const std::string& path) {
  const std::string format = FormatOfFile(path);
  if (format.empty()) return nullptr;
  for (const SensorKindEntry& kind : Registry()) {
    if (kind.dataset_format == format) return &kind;
  }
  return nullptr;
}

KindScenario FindKindScenario(const std::string& name_or_path) {
  if (Registry().empty()) return {};
  std::vector<std::string> candidates = {name_or_path};
  if (name_or_path.find('/') == std::string::npos) {
    const std::string file = name_or_path.size() > 5 &&
                                     name_or_path.substr(name_or_path.size() - 5) == ".json"
                                 ? name_or_path
                                 : name_or_path + ".json";
    const StatusOr<std::string> shared = FindShareFile("scenarios/" + file);
    if (shared.ok()) candidates.push_back(*shared);
    for (const SensorKindEntry& kind : Registry()) {
      if (!kind.scenario_folder.empty()) candidates.push_back(kind.scenario_folder + "/" + file);
    }
  }
  for (const std::string& path : candidates) {
    const std::string format = FormatOfFile(path);
    if (format.empty()) continue;
    for (const SensorKindEntry& kind : Registry()) {
      if (kind.scenario_format == format) return {&kind, path};
    }
    return {};  // the first readable file decides: another kind's scenario
  }
  return {};
}

const KindImporter* FindKindImporter(const std::string& format) {
  for (const SensorKindEntry& kind : Registry()) {
    for (const KindImporter& importer : kind.importers) {
      if (importer.format == format) return &importer;
    }
  }
  return nullptr;
}

namespace internal {
SensorKindRegistrar::SensorKindRegistrar(SensorKindEntry entry) {
  Registry().push_back(std::move(entry));
}
}  // namespace internal

}  // namespace robocal
