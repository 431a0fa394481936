// Test helper: loads a plugin built in this build tree directly with dlopen
// (RTLD_NOW | RTLD_LOCAL) and calls its entry point, without the
// PluginRegistry's search path, so a plugin's own tests do not depend on it.
// Libraries stay loaded for the life of the test process (objects created by
// a plugin must not outlive its code).
#pragma once

#include <dlfcn.h>

#include <map>
#include <memory>
#include <string>

#include "robocal/plugin_abi.h"
#include "test_paths.h"

namespace robocal::testing {

// <build>/plugins/librobocal_<name>.so
inline std::string BuiltPluginFile(const std::string& name) {
  return std::string(robocal::test_paths::BinaryDir()) + "/plugins/librobocal_" + name + ".so";
}

// The PluginInfo of the built plugin `name`, or null with *error set.
inline const PluginInfo* LoadBuiltPlugin(const std::string& name, std::string* error) {
  static std::map<std::string, const PluginInfo*> loaded;
  if (const auto it = loaded.find(name); it != loaded.end()) return it->second;
  const std::string file = BuiltPluginFile(name);
  void* handle = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    *error = file + ": dlopen failed: " + dlerror();
    return nullptr;
  }
  using EntryFn = const PluginInfo* (*)();
  const auto entry = reinterpret_cast<EntryFn>(dlsym(handle, "robocal_plugin_entry"));
  if (entry == nullptr) {
    *error = file + ": no robocal_plugin_entry";
    return nullptr;
  }
  const PluginInfo* info = entry();
  if (info == nullptr || info->abi_version != kPluginAbiVersion) {
    *error = file + ": plugin ABI version differs from the host's";
    return nullptr;
  }
  loaded[name] = info;
  return info;
}

// A sensor from the built sensor plugin `name` and the "sensor" JSON text,
// or null with *error set (the factory's message on bad config).
inline std::unique_ptr<ProjectiveSensor> CreateBuiltSensor(const std::string& name,
                                                      const std::string& config_json,
                                                      std::string* error) {
  const PluginInfo* info = LoadBuiltPlugin(name, error);
  if (info == nullptr) return nullptr;
  if (info->kind != PluginKind::kSensor || info->create_sensor == nullptr) {
    *error = name + ": not a sensor plugin";
    return nullptr;
  }
  std::unique_ptr<SensorModel> sensor(info->create_sensor(config_json, error));
  std::unique_ptr<ProjectiveSensor> camera = TakeProjective(&sensor);
  if (sensor && !camera) *error = name + ": not a camera";
  return camera;
}

}  // namespace robocal::testing
