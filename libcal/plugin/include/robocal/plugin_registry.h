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
// Loading is on demand: the constructor only lists the files; Find() and the
// Create*() calls load the one file named after the plugin asked for, so a
// broken plugin that no one uses cannot harm a command; Plugins() and
// Rejected() load every file (`robocal plugins` probes each in a child
// process instead, docs/plugins.md).
// Loading: dlopen(RTLD_NOW | RTLD_LOCAL), then robocal_plugin_entry(); the
// ABI number is read first and a mismatch refused before any other field is
// touched; then the build tag, the kind, the factory and the name are checked.
// Loaded libraries stay loaded for the life of the process.
#pragma once

#include <memory>
#include <mutex>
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
  // Lists the plugin files of the given folders in order; loads none.
  explicit PluginRegistry(std::vector<std::string> search_path);
  ~PluginRegistry();
  PluginRegistry(const PluginRegistry&) = delete;
  PluginRegistry& operator=(const PluginRegistry&) = delete;

  // The search path described above, for the current environment.
  static std::vector<std::string> DefaultSearchPath();

  std::vector<std::string> SearchPath() const { return search_path_; }
  // Every librobocal_<name>.so on the search path, in search order (absolute).
  const std::vector<std::string>& Files() const { return files_; }
  // "librobocal_<name>.so" -> "<name>"; "" for any other file name.
  static std::string NameOfFile(const std::string& file);
  // Loads every file: the plugins that passed the checks, and (file, reason)
  // of every file that was refused (e.g. an ABI mismatch, a name found twice).
  const std::vector<PluginRecord>& Plugins() const;
  const std::vector<std::pair<std::string, std::string>>& Rejected() const;

  // Loads one file and checks ABI number, build tag, kind and name.
  static StatusOr<PluginRecord> LoadFile(const std::string& file);

  // The plugin called `name` (loads the first file librobocal_<name>.so on
  // the path, once), or an error that lists the plugin files found.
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
  void LoadAll() const;
  const StatusOr<PluginRecord>& LoadedFile(size_t k) const;  // with mutex_ held

  std::vector<std::string> search_path_;
  std::vector<std::string> files_;
  mutable std::mutex mutex_;
  mutable std::vector<std::unique_ptr<StatusOr<PluginRecord>>> loaded_;  // per file, once tried
  mutable bool all_loaded_ = false;
  mutable std::vector<PluginRecord> plugins_;
  mutable std::vector<std::pair<std::string, std::string>> rejected_;
};

}  // namespace robocal
