// Plugin search, loading and ABI checks (docs/plugins.md).
#include "robocal/plugin_registry.h"

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <exception>
#include <memory>
#include <mutex>
#include <optional>
#include <filesystem>
#include <sstream>
#include <system_error>

#include "robocal/share_files.h"

namespace robocal {
namespace {

namespace fs = std::filesystem;

constexpr const char* kEntrySymbol = "robocal_plugin_entry";
constexpr const char* kFilePrefix = "librobocal_";
constexpr const char* kFileSuffix = ".so";

using EntryFn = const PluginInfo* (*)();

std::vector<std::string> SplitColonList(const char* text) {
  std::vector<std::string> parts;
  if (text == nullptr) return parts;
  std::stringstream stream(text);
  std::string part;
  while (std::getline(stream, part, ':')) {
    if (!part.empty()) parts.push_back(part);
  }
  return parts;
}

// Absolute, normalised form of `path` (symlinks resolved when it exists).
std::string CanonicalOrAbsolute(const std::string& path) {
  std::error_code ec;
  fs::path canonical = fs::canonical(path, ec);
  if (!ec) return canonical.string();
  return fs::absolute(path, ec).lexically_normal().string();
}

bool IsDirectory(const std::string& path) {
  std::error_code ec;
  return fs::is_directory(path, ec);
}

// "librobocal_<name>.so" -> "<name>"; "" for any other file name.
std::string PluginNameFromFileName(const std::string& file_name) {
  const std::string prefix = kFilePrefix;
  const std::string suffix = kFileSuffix;
  if (file_name.size() <= prefix.size() + suffix.size()) return "";
  if (file_name.compare(0, prefix.size(), prefix) != 0) return "";
  if (file_name.compare(file_name.size() - suffix.size(), suffix.size(), suffix) != 0) return "";
  return file_name.substr(prefix.size(), file_name.size() - prefix.size() - suffix.size());
}

// The plugin files of one folder, sorted by name.
std::vector<std::string> PluginFilesIn(const std::string& directory) {
  std::vector<std::string> files;
  std::error_code ec;
  for (fs::directory_iterator it(directory, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string file_name = it->path().filename().string();
    if (PluginNameFromFileName(file_name).empty()) continue;
    std::error_code type_ec;
    if (!it->is_regular_file(type_ec)) continue;
    files.push_back(it->path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// Checks the fields of an entry point's PluginInfo; abi_version is read first
// and nothing else is touched when it differs.
Status CheckInfo(const std::string& file, const PluginInfo* info) {
  if (info == nullptr) return Status::Error(file + ": " + kEntrySymbol + "() returned null");
  const std::uint32_t found_abi = info->abi_version;
  if (found_abi != kPluginAbiVersion) {
    return Status::Error(file + ": plugin ABI version " + std::to_string(found_abi) +
                         ", expected " + std::to_string(kPluginAbiVersion) +
                         " (rebuild the plugin against this robocal)");
  }
  const std::string host_tag = HostBuildTag();
  const std::string plugin_tag = info->build_tag != nullptr ? info->build_tag : "";
  if (plugin_tag != host_tag) {
    return Status::Error(file + ": plugin build tag '" + plugin_tag + "', expected '" + host_tag +
                         "' (compiler, Eigen and Ceres must match the host; rebuild the plugin)");
  }
  if (info->kind != PluginKind::kSensor && info->kind != PluginKind::kTarget) {
    return Status::Error(file + ": plugin kind " +
                         std::to_string(static_cast<std::uint32_t>(info->kind)) +
                         ", expected 1 (sensor) or 2 (target)");
  }
  if (info->kind == PluginKind::kSensor && info->create_sensor == nullptr) {
    return Status::Error(file + ": sensor plugin without create_sensor factory");
  }
  if (info->kind == PluginKind::kTarget && info->create_target == nullptr) {
    return Status::Error(file + ": target plugin without create_target factory");
  }
  const std::string name = info->name != nullptr ? info->name : "";
  const std::string expected_name = PluginNameFromFileName(fs::path(file).filename().string());
  if (name.empty() || name != expected_name) {
    return Status::Error(file + ": plugin name '" + name + "', expected '" + expected_name +
                         "' (a plugin file is named librobocal_<name>.so)");
  }
  return Status::Ok();
}

}  // namespace

const char* PluginKindName(PluginKind kind) {
  switch (kind) {
    case PluginKind::kSensor: return "sensor";
    case PluginKind::kTarget: return "target";
  }
  return "unknown";
}

StatusOr<PluginRecord> PluginRegistry::LoadFile(const std::string& file_in) {
  const std::string file = CanonicalOrAbsolute(file_in);
  dlerror();
  void* handle = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* reason = dlerror();
    return Status::Error(file + ": cannot load: " + (reason != nullptr ? reason : "unknown"));
  }
  auto entry = reinterpret_cast<EntryFn>(dlsym(handle, kEntrySymbol));
  if (entry == nullptr) {
    dlclose(handle);
    return Status::Error(file + ": no " + kEntrySymbol + " symbol (not a robocal plugin)");
  }
  const PluginInfo* info = entry();
  const Status checked = CheckInfo(file, info);
  if (!checked.ok()) {
    dlclose(handle);
    return checked;
  }
  // The handle is kept open on purpose: objects made by the plugin may
  // outlive any registry.
  PluginRecord record;
  record.file = file;
  record.kind = info->kind;
  record.name = info->name;
  record.version = info->version != nullptr ? info->version : "";
  record.description = info->description != nullptr ? info->description : "";
  record.info = info;
  return record;
}

std::vector<std::string> PluginRegistry::DefaultSearchPath() {
  std::vector<std::string> candidates = SplitColonList(std::getenv("ROBOCAL_PLUGIN_PATH"));
  const std::string exe_dir = ExecutableDirectory();
  const fs::path install_plugin_dir = ROBOCAL_INSTALL_PLUGIN_DIR;
  if (!exe_dir.empty()) {
    candidates.push_back(exe_dir + "/../plugins");
    candidates.push_back(exe_dir + "/../lib/robocal/plugins");
    if (install_plugin_dir.is_relative()) {
      candidates.push_back(exe_dir + "/../" + install_plugin_dir.string());
    }
  }
  // The build tree's folder serves the executables of that build tree only,
  // so that an installed robocal never mixes in plugins of its build tree.
  const std::string build_root =
      CanonicalOrAbsolute(fs::path(ROBOCAL_BUILD_PLUGIN_DIR).parent_path().string()) + "/";
  const std::string exe_canonical = exe_dir.empty() ? "" : CanonicalOrAbsolute(exe_dir) + "/";
  if (exe_canonical.compare(0, build_root.size(), build_root) == 0) {
    candidates.push_back(ROBOCAL_BUILD_PLUGIN_DIR);
  }
  candidates.push_back(
      install_plugin_dir.is_absolute()
          ? install_plugin_dir.string()
          : std::string(ROBOCAL_INSTALL_PREFIX) + "/" + install_plugin_dir.string());

  std::vector<std::string> path;
  for (const std::string& candidate : candidates) {
    if (!IsDirectory(candidate)) continue;
    const std::string directory = CanonicalOrAbsolute(candidate);
    if (std::find(path.begin(), path.end(), directory) == path.end()) path.push_back(directory);
  }
  return path;
}

PluginRegistry::PluginRegistry(std::vector<std::string> search_path)
    : search_path_(std::move(search_path)) {
  for (const std::string& directory : search_path_) {
    for (const std::string& file : PluginFilesIn(directory)) {
      files_.push_back(CanonicalOrAbsolute(file));
    }
  }
  loaded_.resize(files_.size());
}

PluginRegistry::~PluginRegistry() = default;

std::string PluginRegistry::NameOfFile(const std::string& file) {
  return PluginNameFromFileName(fs::path(file).filename().string());
}

const StatusOr<PluginRecord>& PluginRegistry::LoadedFile(size_t k) const {
  // Called with mutex_ held.
  if (!loaded_[k]) loaded_[k] = std::make_unique<StatusOr<PluginRecord>>(LoadFile(files_[k]));
  return *loaded_[k];
}

void PluginRegistry::LoadAll() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (all_loaded_) return;
  for (size_t k = 0; k < files_.size(); ++k) {
    const StatusOr<PluginRecord>& record = LoadedFile(k);
    if (!record.ok()) {
      rejected_.emplace_back(files_[k], record.message());
      continue;
    }
    auto same_name = std::find_if(plugins_.begin(), plugins_.end(),
                                  [&](const PluginRecord& r) { return r.name == record->name; });
    if (same_name != plugins_.end()) {
      if (same_name->file != record->file) {
        rejected_.emplace_back(record->file, "plugin '" + record->name +
                                                 "' is already loaded from " + same_name->file);
      }
      continue;
    }
    plugins_.push_back(*record);
  }
  all_loaded_ = true;
}

const std::vector<PluginRecord>& PluginRegistry::Plugins() const {
  LoadAll();
  return plugins_;
}

const std::vector<std::pair<std::string, std::string>>& PluginRegistry::Rejected() const {
  LoadAll();
  return rejected_;
}

std::string PluginRegistry::DescribeFound() const {
  std::ostringstream text;
  text << "plugin files found:";
  std::vector<std::string> names;
  for (const std::string& file : files_) {
    const std::string name = NameOfFile(file);
    if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
  }
  if (names.empty()) text << " none";
  for (size_t i = 0; i < names.size(); ++i) text << (i == 0 ? " " : ", ") << names[i];
  text << " (see `robocal plugins`); search path:";
  if (search_path_.empty()) text << " empty";
  for (const std::string& directory : search_path_) text << " " << directory;
  return text.str();
}

StatusOr<PluginRecord> PluginRegistry::Find(const std::string& name, PluginKind kind) const {
  // Files of that name are loaded in search order until one passes the
  // checks (as LoadAll() takes them); later files of the name stay unloaded.
  const std::lock_guard<std::mutex> lock(mutex_);
  std::optional<Status> refused;
  for (size_t k = 0; k < files_.size(); ++k) {
    if (NameOfFile(files_[k]) != name) continue;
    const StatusOr<PluginRecord>& record = LoadedFile(k);
    if (!record.ok()) {
      if (!refused) refused = record.status();
      continue;
    }
    if (record->kind != kind) {
      return Status::Error("plugin '" + name + "' (" + record->file + ") is a " +
                           PluginKindName(record->kind) + " plugin, expected a " +
                           PluginKindName(kind) + " plugin");
    }
    return *record;
  }
  if (refused) return *refused;
  return Status::Error("no " + std::string(PluginKindName(kind)) + " plugin named '" + name +
                       "'; " + DescribeFound());
}

StatusOr<std::unique_ptr<SensorModel>> PluginRegistry::CreateSensor(
    const std::string& name, const std::string& config_json) const {
  StatusOr<PluginRecord> record = Find(name, PluginKind::kSensor);
  if (!record.ok()) return record.status();
  std::string error;
  std::unique_ptr<SensorModel> sensor;
  try {
    sensor.reset(record->info->create_sensor(config_json, &error));
  } catch (const std::exception& e) {
    error = std::string("exception: ") + e.what();
  }
  if (!sensor) {
    return Status::Error("sensor plugin '" + name + "': " +
                         (error.empty() ? std::string("factory returned null") : error));
  }
  return sensor;
}

StatusOr<std::unique_ptr<TargetModel>> PluginRegistry::CreateTarget(
    const std::string& name, const std::string& config_json, const std::string& base_dir) const {
  StatusOr<PluginRecord> record = Find(name, PluginKind::kTarget);
  if (!record.ok()) return record.status();
  std::string error;
  std::unique_ptr<TargetModel> target;
  try {
    target.reset(record->info->create_target(config_json, base_dir, &error));
  } catch (const std::exception& e) {
    error = std::string("exception: ") + e.what();
  }
  if (!target) {
    return Status::Error("target plugin '" + name + "': " +
                         (error.empty() ? std::string("factory returned null") : error));
  }
  return target;
}

namespace {

// `created` as the interface `take` extracts, or `error` when it is of the other kind.
template <typename Kind, typename Base>
StatusOr<std::unique_ptr<Kind>> AsKind(StatusOr<std::unique_ptr<Base>> created,
                                       std::unique_ptr<Kind> (*take)(std::unique_ptr<Base>*),
                                       const std::string& error) {
  if (!created.ok()) return created.status();
  std::unique_ptr<Kind> typed = take(&*created);
  if (!typed) return Status::Error(error);
  return typed;
}

}  // namespace

StatusOr<std::unique_ptr<ProjectiveSensor>> PluginRegistry::CreateCamera(
    const std::string& name, const std::string& config_json) const {
  return AsKind(CreateSensor(name, config_json), &TakeProjective,
                "sensor plugin '" + name + "' is a 3D (point) sensor; expected a camera (pixels)");
}

StatusOr<std::unique_ptr<PointSensor>> PluginRegistry::CreatePointSensor(
    const std::string& name, const std::string& config_json) const {
  return AsKind(CreateSensor(name, config_json), &TakePoint,
                "sensor plugin '" + name + "' is a camera; expected a 3D (point) sensor");
}

StatusOr<std::unique_ptr<PointTarget>> PluginRegistry::CreatePointTarget(
    const std::string& name, const std::string& config_json, const std::string& base_dir) const {
  return AsKind(CreateTarget(name, config_json, base_dir), &TakePointTarget,
                "target plugin '" + name +
                    "' is a surface target (matched in point clouds); expected a target with "
                    "control points found in images");
}

StatusOr<std::unique_ptr<SurfaceTarget>> PluginRegistry::CreateSurfaceTarget(
    const std::string& name, const std::string& config_json, const std::string& base_dir) const {
  return AsKind(CreateTarget(name, config_json, base_dir), &TakeSurfaceTarget,
                "target plugin '" + name +
                    "' has control points found in images; expected a surface target");
}

}  // namespace robocal
