// The simulator: turns a Scenario into an observation-level Dataset plus the
// ground truth it was made from (docs/simulation.md). It plays the real robot:
// joint readings come from the inverse kinematics of the TRUE model, image
// points from the TRUE camera, with Gaussian pixel noise.
#pragma once

#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "robocal/dataset.h"
#include "robocal/rigid3.h"
#include "robocal/scenario_io.h"
#include "robocal/sensor_model.h"
#include "robocal/status.h"
#include "robocal/system_state.h"

namespace robocal {

// Where the parameters that are not estimated (fixed by default, Section 3.3)
// stand in the dataset (paper Table 2):
//   kTruth:   their true offsets are folded into the dataset's nominal robot
//             model, so the calibration sees them exactly (truth offset 0);
//   kNominal: the dataset's robot model is the plain nominal one; their true
//             offsets stay in truth.json and the calibration cannot see them.
enum class FixedAt { kTruth, kNominal };
const char* FixedAtName(FixedAt fixed_at);  // "truth" | "nominal"

struct SimulationOptions {
  std::uint64_t seed = 1;
  std::optional<double> noise_px;  // default: the scenario's
  double error_factor = 1.0;       // times the Table 1 amplitudes
  std::optional<int> poses;        // per station; default: the scenario's
  FixedAt fixed_at = FixedAt::kTruth;
  int max_attempts_per_pose = 5000;
  // Scans (SimulateScans, scan_simulation.h) only:
  std::optional<double> noise_m;     // sigma of the point noise; default: the scenario's
  std::optional<int> pixel_stride;   // every n-th row and column; default: the scenario's
  std::string cloud_folder;          // write each scan there as PLY (else keep it in memory)
};

// One simulated capture, with what the dataset does not keep.
struct SimulatedCapture {
  int station = 0;
  std::vector<double> joints;  // rad
  Rigid3d T_s_w;               // true camera pose (from the true forward kinematics)
  double tilt = 0.0;           // rad, optical axis vs plate normal
  double visible_fraction = 0.0;  // of the control points; scans: of the used faces' area
  // Scans: the points in s when SimulationOptions::cloud_folder is empty,
  // and how many points the scan has (object, table and outliers).
  std::vector<Eigen::Vector3d> cloud_s;
  std::size_t cloud_points = 0;
};

struct Simulation {
  Dataset dataset;    // observation-level; robot = nominal (+ fixed truth, see FixedAt)
  SystemState truth;  // offsets relative to dataset.robot; camera with names and units
  std::vector<std::string> fixed_parameters;  // not estimated by default
  std::vector<std::string> folded_parameters; // kTruth: fixed parameters folded into dataset.robot
  std::vector<SimulatedCapture> captures;
  std::uint64_t seed = 0;
  double noise_px = 0.0;
  double noise_m = 0.0;  // scans
  double error_factor = 0.0;
  FixedAt fixed_at = FixedAt::kTruth;
  std::string scenario_name;
};

// `sensor` is the scenario's true sensor model, made from
// scenario.SensorConfigJson() (CreateScenarioSensor() and the two-argument
// Simulate() of robocal/plugin_context.h do that through the plugin registry).
// Errors: bad options, camera values that do not fit `sensor`, or no valid
// pose within max_attempts_per_pose (the message names the constraint that
// failed most).
StatusOr<Simulation> Simulate(const Scenario& scenario, const ProjectiveSensor& sensor,
                              const SimulationOptions& options);

// Intrinsics vector of `sensor` from values by name; error names a missing one.
StatusOr<std::vector<double>> IntrinsicsByName(const SensorModel& sensor,
                                               const std::map<std::string, double>& values,
                                               const std::string& what);

// Draws a camera pose looking at the plate (docs/simulation.md "Poses"): the
// optical axis within max_tilt of the plate normal, the camera on the
// printed side of the plate (sampling.printed_side), distance uniform in [min, max] to an aim point near the plate
// centre, roll uniform. Returns T_s_w.
Rigid3d SampleCameraPose(const PoseSampling& sampling, const Eigen::Vector3d& plate_centre_w,
                         std::mt19937_64* rng);

// Angle between the optical axis (z of s) and the plate normal (z of w), rad.
double PlateTilt(const Rigid3d& T_s_w);

// Projects the control points with `intrinsics` from T_s_w and keeps those
// inside the image [-0.5, W - 0.5] x [-0.5, H - 0.5]; adds N(0, noise_px^2)
// to each coordinate when rng is given.
std::vector<ImagePoint> ProjectVisiblePoints(const ProjectiveSensor& sensor,
                                             const std::vector<double>& intrinsics,
                                             const Rigid3d& T_s_w,
                                             const std::vector<ControlPoint>& points,
                                             double noise_px, std::mt19937_64* rng);

// Centroid of the control points in w.
Eigen::Vector3d PlateCentre(const std::vector<ControlPoint>& points);

}  // namespace robocal
