// The process-wide plugin registry and its conveniences (robocal/plugin_context.h).
#include "robocal/plugin_context.h"

#include <nlohmann/json.hpp>

#include "robocal/file_io.h"
#include "robocal/scan_simulation.h"

namespace robocal {
namespace {

// The target of the dataset's "target" section, for the control points and
// the printed side; errors read "<dataset>: target: ...".
StatusOr<std::unique_ptr<PointTarget>> DatasetTarget(const Dataset& dataset) {
  if (dataset.target.plugin.empty() || dataset.target.definition_file.empty()) {
    return Status::Error(dataset.path + ": target: no control points and no target definition");
  }
  StatusOr<std::string> text = ReadTextFile(dataset.target.definition_file);
  ROBOCAL_RETURN_IF_ERROR(text.status());
  const std::string& file = dataset.target.definition_file;
  StatusOr<std::unique_ptr<PointTarget>> target = GlobalPluginRegistry().CreatePointTarget(
      dataset.target.plugin, *text, file.substr(0, file.find_last_of('/')));
  if (!target.ok()) return target.status().WithPrefix(dataset.path + ": target: ");
  return target;
}

}  // namespace

const PluginRegistry& GlobalPluginRegistry() {
  static const PluginRegistry registry(PluginRegistry::DefaultSearchPath());
  return registry;
}

StatusOr<Scenario> LoadScenario(const std::string& path) {
  return LoadScenario(path, GlobalPluginRegistry());
}

StatusOr<Scenario> LoadDefaultScenario() { return LoadDefaultScenario(GlobalPluginRegistry()); }

StatusOr<std::unique_ptr<ProjectiveSensor>> CreateScenarioSensor(const Scenario& scenario) {
  return GlobalPluginRegistry().CreateCamera(scenario.sensor_plugin, scenario.SensorConfigJson());
}

namespace {

// A 3D scenario: the point sensor made with the noise wanted (its
// "precision"."sigma_mm" = options.noise_m) and the surface target.
StatusOr<Simulation> SimulateScanScenario(Scenario scenario, const SimulationOptions& options) {
  if (options.noise_m) scenario.noise_m = *options.noise_m;
  StatusOr<std::unique_ptr<PointSensor>> sensor =
      GlobalPluginRegistry().CreatePointSensor(scenario.sensor_plugin, scenario.SensorConfigJson());
  if (!sensor.ok()) return sensor.status().WithPrefix(scenario.path + ": sensor: ");
  StatusOr<std::string> definition = ReadTextFile(scenario.target_definition_file);
  ROBOCAL_RETURN_IF_ERROR(definition.status());
  const std::string& file = scenario.target_definition_file;
  StatusOr<std::unique_ptr<SurfaceTarget>> target = GlobalPluginRegistry().CreateSurfaceTarget(
      scenario.target_plugin, *definition, file.substr(0, file.find_last_of('/')));
  if (!target.ok()) return target.status().WithPrefix(scenario.path + ": target: ");
  return SimulateScans(scenario, **sensor, **target, options);
}

}  // namespace

StatusOr<Simulation> Simulate(const Scenario& scenario, const SimulationOptions& options) {
  if (scenario.surface_target) return SimulateScanScenario(scenario, options);
  StatusOr<std::unique_ptr<ProjectiveSensor>> sensor = CreateScenarioSensor(scenario);
  if (!sensor.ok()) return sensor.status().WithPrefix(scenario.path + ": sensor: ");
  return Simulate(scenario, **sensor, options);
}

StatusOr<std::unique_ptr<SensorModel>> DatasetSensor(const Dataset& dataset) {
  StatusOr<std::unique_ptr<SensorModel>> sensor =
      GlobalPluginRegistry().CreateSensor(dataset.sensor.plugin, dataset.sensor.config_json);
  if (!sensor.ok()) return sensor.status().WithPrefix(dataset.path + ": sensor: ");
  return sensor;
}

StatusOr<std::unique_ptr<ProjectiveSensor>> DatasetCamera(const Dataset& dataset) {
  StatusOr<std::unique_ptr<ProjectiveSensor>> camera =
      GlobalPluginRegistry().CreateCamera(dataset.sensor.plugin, dataset.sensor.config_json);
  if (!camera.ok()) return camera.status().WithPrefix(dataset.path + ": sensor: ");
  return camera;
}

StatusOr<std::unique_ptr<ProjectiveSensor>> ResultCamera(const SystemState& state, int image_width,
                                                         int image_height) {
  nlohmann::json config;
  config["plugin"] = state.sensor_plugin;
  if (!state.distortion.empty()) config["distortion"] = state.distortion;
  config["image_size_px"] = {image_width, image_height};
  StatusOr<std::unique_ptr<ProjectiveSensor>> camera =
      GlobalPluginRegistry().CreateCamera(state.sensor_plugin, config.dump());
  if (!camera.ok()) return camera.status().WithPrefix("state.sensor_plugin: ");
  std::vector<std::string> names;
  for (const ParameterInfo& parameter : (*camera)->Parameters()) names.push_back(parameter.name);
  if (names != state.intrinsic_names || state.intrinsics.size() != names.size()) {
    std::string expected;
    for (const std::string& name : names) expected += (expected.empty() ? "" : ", ") + name;
    return Status::Error("state.intrinsic_names: expected the " + state.sensor_plugin + " " +
                         state.distortion + " camera's parameters " + expected +
                         ", with one value each");
  }
  return camera;
}

StatusOr<std::unique_ptr<PointSensor>> DatasetPointSensor(const Dataset& dataset) {
  StatusOr<std::unique_ptr<PointSensor>> sensor =
      GlobalPluginRegistry().CreatePointSensor(dataset.sensor.plugin, dataset.sensor.config_json);
  if (!sensor.ok()) return sensor.status().WithPrefix(dataset.path + ": sensor: ");
  return sensor;
}

StatusOr<std::unique_ptr<SurfaceTarget>> CreateDatasetSurfaceTarget(const Dataset& dataset) {
  if (dataset.target.plugin.empty() || dataset.target.definition_file.empty()) {
    return Status::Error(dataset.path + ": target: expected a surface target with a definition "
                                        "file (e.g. \"plugin\": \"cad_frustum\")");
  }
  StatusOr<std::string> text = ReadTextFile(dataset.target.definition_file);
  ROBOCAL_RETURN_IF_ERROR(text.status());
  const std::string& file = dataset.target.definition_file;
  StatusOr<std::unique_ptr<SurfaceTarget>> target = GlobalPluginRegistry().CreateSurfaceTarget(
      dataset.target.plugin, *text, file.substr(0, file.find_last_of('/')));
  if (!target.ok()) return target.status().WithPrefix(dataset.path + ": target: ");
  return target;
}

StatusOr<std::unique_ptr<PointTarget>> CreateDatasetTarget(const Dataset& dataset) {
  if (dataset.target.plugin.empty() || dataset.target.definition_file.empty()) {
    return Status::Error(dataset.path +
                         ": target: image captures need a target plugin and definition file "
                         "to detect the control points");
  }
  const std::string& file = dataset.target.definition_file;
  StatusOr<std::string> text = ReadTextFile(file);
  if (!text.ok()) return Status::Error(dataset.path + ": target.definition: " + text.message());
  const size_t slash = file.find_last_of('/');
  const std::string base_dir =
      slash == std::string::npos ? std::string(".") : file.substr(0, slash);
  StatusOr<std::unique_ptr<PointTarget>> target =
      GlobalPluginRegistry().CreatePointTarget(dataset.target.plugin, *text, base_dir);
  if (!target.ok()) return Status::Error(dataset.path + ": target: " + target.message());
  return target;
}

StatusOr<std::vector<ControlPoint>> DatasetControlPoints(const Dataset& dataset) {
  if (!dataset.target.control_points.empty()) return dataset.target.control_points;
  StatusOr<std::unique_ptr<PointTarget>> target = DatasetTarget(dataset);
  ROBOCAL_RETURN_IF_ERROR(target.status());
  return (*target)->ControlPoints();
}

StatusOr<int> DatasetPrintedSide(const Dataset& dataset) {
  if (!dataset.target.control_points.empty() && dataset.target.definition_file.empty()) return -1;
  StatusOr<std::unique_ptr<PointTarget>> target = DatasetTarget(dataset);
  ROBOCAL_RETURN_IF_ERROR(target.status());
  return (*target)->PrintedSide();
}

}  // namespace robocal
