// The plugin ABI: what crosses the dlopen boundary (docs/plugins.md).
//
// Every plugin shared library exports exactly one C symbol,
//
//   extern "C" const robocal::PluginInfo* robocal_plugin_entry(void);
//
// returning a static PluginInfo. Its first field, abi_version, is frozen at
// offset 0 forever so that the host can read it from any plugin, old or new,
// and refuse a mismatch before touching anything else. The host also compares
// build_tag (compiler, Eigen and Ceres versions) because the interfaces pass
// Eigen types and std::string by reference.
//
// Write a plugin with ROBOCAL_DEFINE_SENSOR_PLUGIN / ROBOCAL_DEFINE_TARGET_PLUGIN
// (below) and the CMake helper robocal_add_plugin().
#pragma once

#include <cstddef>
#include <cstdint>
#include <exception>
#include <type_traits>
#include <string>

#include <Eigen/Core>
#include <ceres/version.h>

#include "robocal/sensor_model.h"
#include "robocal/target_model.h"

namespace robocal {

// Bump when anything in PluginInfo or the interfaces of sensor_model.h and
// target_model.h changes.
// 3: sensors and targets split by kind (ProjectiveSensor / PointSensor,
//    PointTarget / SurfaceTarget), SensorModel::StartValues.
constexpr std::uint32_t kPluginAbiVersion = 3;

#define ROBOCAL_STRINGIFY_INNER(x) #x
#define ROBOCAL_STRINGIFY(x) ROBOCAL_STRINGIFY_INNER(x)

// e.g. "gcc-12.2.0;eigen-3.4.0;ceres-2.1.0"
#define ROBOCAL_PLUGIN_BUILD_TAG                                                  \
  "gcc-" ROBOCAL_STRINGIFY(__GNUC__) "." ROBOCAL_STRINGIFY(__GNUC_MINOR__) "."    \
  ROBOCAL_STRINGIFY(__GNUC_PATCHLEVEL__)                                          \
  ";eigen-" ROBOCAL_STRINGIFY(EIGEN_WORLD_VERSION) "." ROBOCAL_STRINGIFY(         \
      EIGEN_MAJOR_VERSION) "." ROBOCAL_STRINGIFY(EIGEN_MINOR_VERSION)             \
  ";ceres-" CERES_VERSION_STRING

inline const char* HostBuildTag() { return ROBOCAL_PLUGIN_BUILD_TAG; }

enum class PluginKind : std::uint32_t { kSensor = 1, kTarget = 2 };

// Factories return a new object owned by the caller (wrap in unique_ptr), or
// null with *error set. `config_json` is the JSON text of the dataset's
// "sensor" object or of the target definition file; `base_dir` resolves
// relative paths inside it.
using CreateSensorFn = SensorModel* (*)(const std::string& config_json, std::string* error);
using CreateTargetFn = TargetModel* (*)(const std::string& config_json,
                                        const std::string& base_dir, std::string* error);

struct PluginInfo {
  std::uint32_t abi_version;  // Frozen first field: kPluginAbiVersion.
  const char* build_tag;      // ROBOCAL_PLUGIN_BUILD_TAG of the plugin's build.
  PluginKind kind;
  const char* name;           // e.g. "camera", "halcon_circles"
  const char* version;        // the plugin's own version, e.g. "1.0.0"
  const char* description;    // one line
  CreateSensorFn create_sensor;  // set for kSensor
  CreateTargetFn create_target;  // set for kTarget
};

// The host reads abi_version before trusting anything else in the struct.
static_assert(std::is_standard_layout_v<PluginInfo>, "PluginInfo must stay standard-layout");
static_assert(offsetof(PluginInfo, abi_version) == 0, "abi_version is frozen at offset 0");

// The body of a sensor plugin's factory (CreateSensorFn) for a sensor built
// from its parsed config:
//   config = parse(config_json);  return new Sensor(*config);
// On a parse error: null with *error = its message. No exception crosses the
// dlopen boundary: one becomes null with *error = "<plugin_name>: <what>".
template <typename Sensor, typename Parse>
SensorModel* CreateSensorFromConfig(const char* plugin_name, Parse parse,
                                    const std::string& config_json, std::string* error) {
  try {
    auto config = parse(config_json);
    if (!config.ok()) {
      if (error != nullptr) *error = config.message();
      return nullptr;
    }
    return new Sensor(*config);
  } catch (const std::exception& e) {
    if (error != nullptr) *error = std::string(plugin_name) + ": " + e.what();
    return nullptr;
  }
}

}  // namespace robocal

#define ROBOCAL_PLUGIN_EXPORT extern "C" __attribute__((visibility("default")))

// Defines the entry point of a sensor plugin whose factory is `factory`.
#define ROBOCAL_DEFINE_SENSOR_PLUGIN(name, version, description, factory)            \
  ROBOCAL_PLUGIN_EXPORT const ::robocal::PluginInfo* robocal_plugin_entry(void) {    \
    static const ::robocal::PluginInfo info{::robocal::kPluginAbiVersion,           \
                                            ROBOCAL_PLUGIN_BUILD_TAG,               \
                                            ::robocal::PluginKind::kSensor,         \
                                            name, version, description, factory,    \
                                            nullptr};                               \
    return &info;                                                                   \
  }

// Defines the entry point of a sensor plugin together with its factory, which
// builds a `Sensor` from the dataset's "sensor" object as validated by
// `parse` (robocal::CreateSensorFromConfig: null with *error set on bad
// input). Use once per plugin, at global scope.
#define ROBOCAL_DEFINE_SENSOR_PLUGIN_FROM_CONFIG(name, version, description, Sensor, parse)  \
  namespace {                                                                            \
  ::robocal::SensorModel* RobocalCreatePluginSensor(const std::string& config_json,      \
                                                    std::string* error) {                \
    return ::robocal::CreateSensorFromConfig<Sensor>(name, parse, config_json, error);   \
  }                                                                                      \
  }                                                                                      \
  ROBOCAL_DEFINE_SENSOR_PLUGIN(name, version, description, &RobocalCreatePluginSensor)

// Defines the entry point of a target plugin whose factory is `factory`.
#define ROBOCAL_DEFINE_TARGET_PLUGIN(name, version, description, factory)            \
  ROBOCAL_PLUGIN_EXPORT const ::robocal::PluginInfo* robocal_plugin_entry(void) {    \
    static const ::robocal::PluginInfo info{::robocal::kPluginAbiVersion,           \
                                            ROBOCAL_PLUGIN_BUILD_TAG,               \
                                            ::robocal::PluginKind::kTarget,         \
                                            name, version, description, nullptr,    \
                                            factory};                               \
    return &info;                                                                   \
  }
