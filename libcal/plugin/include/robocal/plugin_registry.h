// Finds, loads and checks plugins (docs/plugins.md).
//
// Search path, in order (duplicates removed, missing folders skipped):
//   1. the directories of ROBOCAL_PLUGIN_PATH (colon separated),
//   2. next to the running executable: <exe>/../plugins, <exe>/../lib/robocal/plugins
//      and <exe>/../<install plugin dir> (the build tree or a relocated install),
//   3. the build tree's plugin folder (ROBOCAL_BUILD_PLUGIN_DIR), only for
//      executables inside that build tree,
//   4. the install prefix's plugin folder.
// A plugin file is named librobocal_<name>.so. A plugin name found twice is
// taken from the first directory; the later file is listed as refused.
//
// Loading: dlopen(RTLD_NOW | RTLD_LOCAL), then robocal_plugin_entry(); the
// ABI number is read first and a mismatch refused before any other field is
// touched; then the build tag, the kind, the factory and the name are checked.
// Loaded libraries stay loaded for the life of the process.
#pragma once

#include <memory>
#include <string>
#include <utility>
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
  const PluginInfo* info = nullptr;  // valid for the life of the process
};

// "sensor" or "target".
const char* PluginKindName(PluginKind kind);

// A set of loaded plugins. Code below the pipeline module takes a
// `const PluginRegistry&` (or the sensor/target it made); the process-wide
// instance over DefaultSearchPath() is GlobalPluginRegistry() in
// robocal/plugin_context.h, which only the pipeline module and app/ can name.
class PluginRegistry {
 public:
  // Scans the given folders in order; files that fail to load or are refused
  // are kept in Rejected() with the reason (e.g. an ABI mismatch).
  explicit PluginRegistry(std::vector<std::string> search_path);

  // The search path described above, for the current environment.
  static std::vector<std::string> DefaultSearchPath();

  std::vector<std::string> SearchPath() const { return search_path_; }
  const std::vector<PluginRecord>& Plugins() const { return plugins_; }
  // (file, reason) of every file that was refused.
  const std::vector<std::pair<std::string, std::string>>& Rejected() const { return rejected_; }

  // Loads one file and checks ABI number, build tag, kind and name.
  static StatusOr<PluginRecord> LoadFile(const std::string& file);

  // The plugin called `name`, or an error that lists the plugins found.
  StatusOr<PluginRecord> Find(const std::string& name, PluginKind kind) const;

  StatusOr<std::unique_ptr<SensorModel>> CreateSensor(const std::string& name,
                                                      const std::string& config_json) const;
  StatusOr<std::unique_ptr<TargetModel>> CreateTarget(const std::string& name,
                                                      const std::string& config_json,
                                                      const std::string& base_dir) const;

  // The same, for the kind the caller needs; a plugin of the other kind is an
  // error that says what it is ("... is a 3D (point) sensor; expected a camera").
  StatusOr<std::unique_ptr<ProjectiveSensor>> CreateCamera(const std::string& name,
                                                           const std::string& config_json) const;
  StatusOr<std::unique_ptr<PointSensor>> CreatePointSensor(const std::string& name,
                                                           const std::string& config_json) const;
  StatusOr<std::unique_ptr<PointTarget>> CreatePointTarget(const std::string& name,
                                                           const std::string& config_json,
                                                           const std::string& base_dir) const;
  StatusOr<std::unique_ptr<SurfaceTarget>> CreateSurfaceTarget(const std::string& name,
                                                               const std::string& config_json,
                                                               const std::string& base_dir) const;

 private:
  std::string DescribeFound() const;

  std::vector<std::string> search_path_;
  std::vector<PluginRecord> plugins_;
  std::vector<std::pair<std::string, std::string>> rejected_;
};

}  // namespace robocal
