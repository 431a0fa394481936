// Finds, loads and checks plugins (docs/plugins.md).
//
// Search path, in order: the directories of ROBOCAL_PLUGIN_PATH (colon
// separated), the build tree's plugin folder, the install prefix's plugin
// folder. A plugin name found twice is taken from the first directory.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "robocal/plugin_abi.h"
#include "robocal/status.h"

namespace robocal {

struct PluginRecord {
  std::string file;          // absolute path of the .so
  PluginKind kind = PluginKind::kSensor;
  std::string name;
  std::string version;
  std::string description;
  const PluginInfo* info = nullptr;  // valid while the registry lives
};

class PluginRegistry {
 public:
  // Scans the search path. Files that fail to load or are refused are kept
  // in Rejected() with the reason (e.g. an ABI mismatch).
  static PluginRegistry& Global();

  std::vector<std::string> SearchPath() const;
  const std::vector<PluginRecord>& Plugins() const;
  const std::vector<std::pair<std::string, std::string>>& Rejected() const;

  // Loads one file and checks ABI number and build tag.
  static StatusOr<PluginRecord> LoadFile(const std::string& file);

  StatusOr<std::unique_ptr<SensorModel>> CreateSensor(const std::string& name,
                                                      const std::string& config_json) const;
  StatusOr<std::unique_ptr<TargetModel>> CreateTarget(const std::string& name,
                                                      const std::string& config_json,
                                                      const std::string& base_dir) const;

 private:
  PluginRegistry();
  std::vector<PluginRecord> plugins_;
  std::vector<std::pair<std::string, std::string>> rejected_;
};

// Finds a file under share/ (robots/, targets/, scenarios/): ROBOCAL_SHARE_DIR,
// then the source tree's share/, then the install prefix's share/robocal.
StatusOr<std::string> FindShareFile(const std::string& relative_path);

}  // namespace robocal
