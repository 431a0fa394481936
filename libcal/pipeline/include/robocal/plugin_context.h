// The process-wide plugin registry and the conveniences that reach plugins
// through it (module `pipeline`, docs/architecture.md). Everything below the
// pipeline takes a `const PluginRegistry&` or the SensorModel / TargetModel
// it made; only this module and app/ name GlobalPluginRegistry(), so the
// library never depends on which plugins happen to be installed.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "robocal/dataset.h"
#include "robocal/plugin_registry.h"
#include "robocal/scenario_io.h"
#include "robocal/sensor_model.h"
#include "robocal/simulator.h"
#include "robocal/status.h"
#include "robocal/system_state.h"
#include "robocal/target_model.h"

namespace robocal {

// Scans PluginRegistry::DefaultSearchPath() once, on first use, and lives for
// the rest of the process.
const PluginRegistry& GlobalPluginRegistry();

// LoadScenario(path, GlobalPluginRegistry()) and the default scenario.
StatusOr<Scenario> LoadScenario(const std::string& path);
StatusOr<Scenario> LoadDefaultScenario();

// The scenario's true sensor model, from scenario.SensorConfigJson().
StatusOr<std::unique_ptr<ProjectiveSensor>> CreateScenarioSensor(const Scenario& scenario);

// Simulate(scenario, sensor, options) with the scenario's sensor plugin;
// error "<scenario>: sensor: ..." when it cannot be created. A 3D scenario
// (scenario.surface_target) is simulated with scans instead: SimulateScans
// (scan_simulation.h) with its point sensor, created with the noise
// options.noise_m (default scenario.noise_m), and its surface target.
StatusOr<Simulation> Simulate(const Scenario& scenario, const SimulationOptions& options);

// The dataset's sensor, of either kind. Errors: "<dataset>: sensor: ...".
StatusOr<std::unique_ptr<SensorModel>> DatasetSensor(const Dataset& dataset);
// The dataset's sensor as a camera; a 3D sensor is an error.
StatusOr<std::unique_ptr<ProjectiveSensor>> DatasetCamera(const Dataset& dataset);

// The camera of a result: its sensor plugin and distortion model with the
// image size, checked to have the result's interior orientation names in
// their order. Errors name the field ("state.intrinsic_names: ...").
StatusOr<std::unique_ptr<ProjectiveSensor>> ResultCamera(const SystemState& state, int image_width,
                                                         int image_height);

// The dataset's sensor as a 3D point sensor; a camera is an error.
StatusOr<std::unique_ptr<PointSensor>> DatasetPointSensor(const Dataset& dataset);
// The dataset's target as a surface (e.g. cad_frustum). Errors name the
// dataset and the field.
StatusOr<std::unique_ptr<SurfaceTarget>> CreateDatasetSurfaceTarget(const Dataset& dataset);

// The dataset's target (with control points, for image captures), created
// from its plugin name and definition file. Errors name the dataset and the field.
StatusOr<std::unique_ptr<PointTarget>> CreateDatasetTarget(const Dataset& dataset);

// The dataset's control points: the explicit list, else the target plugin's.
StatusOr<std::vector<ControlPoint>> DatasetControlPoints(const Dataset& dataset);

// PointTarget::PrintedSide() of the dataset's target plugin; -1 (the HALCON
// convention) for explicit control points.
StatusOr<int> DatasetPrintedSide(const Dataset& dataset);

}  // namespace robocal
