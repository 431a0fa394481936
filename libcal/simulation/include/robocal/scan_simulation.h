// The simulation of a 3D cell (docs/simulation.md "3D scenarios"): the
// scenario's robot, hand-eye and object placements as for cameras
// (Simulate, simulator.h: the same true model, FixedAt and pose drawing), but
// each capture is a scan of the SurfaceTarget on its table (SimulateScan,
// scan_simulator.h) with ObservationSource::kCloud.
#pragma once

#include "robocal/scan_simulator.h"
#include "robocal/simulator.h"
#include "robocal/target_model.h"

namespace robocal {

// The scan settings of a scenario as the scan simulator's options: its
// geometry (sensor image size, working range from `sensor`, scenario.scan)
// and the table under `object` (z at scenario.scan.table_z_w or the lowest
// vertex, centred under the object's footprint).
ScanOptions ScenarioScanOptions(const Scenario& scenario, const PointSensor& sensor,
                                const SurfaceIndex& object);

// `sensor` must be made from scenario.SensorConfigJson() with the noise
// wanted (plugin_context.h's Simulate does that, with options.noise_m):
// its PointCovariance is the noise; noise 0 (options.noise_m or
// scenario.noise_m) switches the noise off. A candidate pose is refused
// when less than scenario.poses.min_visible_fraction of the used faces'
// area would be measured (VisibleFraction). Each scan is written to
// options.cloud_folder as "station<l>_scan<k>.ply" (binary PLY, metres, in
// s) when the folder is given, else kept in SimulatedCapture::cloud_s.
StatusOr<Simulation> SimulateScans(const Scenario& scenario, const PointSensor& sensor,
                                   const SurfaceTarget& target, const SimulationOptions& options);

}  // namespace robocal
