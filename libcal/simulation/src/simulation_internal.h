// What the camera simulation (Simulate, simulator.cc) and the scan
// simulation (SimulateScans, scan_simulation.cc) share: the true model and
// the dataset's frame, and the drawing of reachable poses per station.
#pragma once

#include <functional>
#include <random>

#include "robocal/simulator.h"

namespace robocal::internal {

// Draws the true joint offsets (Table 1 x error factor), folds the fixed
// parameters into the dataset's robot (FixedAt), fills simulation->truth
// (intrinsics from scenario.camera_truth by the sensor's parameter names)
// and the dataset's robot, sensor and target. Errors name the scenario's
// sensor.truth / sensor.start.
Status PrepareSimulation(const Scenario& scenario, const SensorModel& sensor,
                         const SimulationOptions& options, std::mt19937_64* rng,
                         Simulation* simulation);

// Whether a candidate sensor pose T_s_w sees enough of the target.
using PoseVisibility = std::function<bool(const Rigid3d& T_s_w)>;
// Fills the observation of one accepted capture (the k-th over all stations)
// from the pose the true robot reached; capture->joints and simulated's
// station, joints, T_s_w and tilt are set already.
using PoseObservation = std::function<Status(int k, const Rigid3d& T_s_w, Capture* capture,
                                             SimulatedCapture* simulated)>;

// For each station, `poses` captures: sensor poses drawn around aim_w
// (SampleCameraPose), refused when tilted beyond scenario.poses.max_tilt,
// not `visible`, or out of reach of the true robot (inverse kinematics).
Status DrawStationPoses(const Scenario& scenario, const SimulationOptions& options,
                        const Eigen::Vector3d& aim_w, int poses, const PoseVisibility& visible,
                        const PoseObservation& observe, std::mt19937_64* rng,
                        Simulation* simulation);

}  // namespace robocal::internal
