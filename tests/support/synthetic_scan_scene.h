// Synthetic 3D-scan problems for the Gauss-Helmert tests, after the paper's
// 3D cell (NOTES.md "Scenarios"): nominal UR3e with Table-1 joint errors,
// hand-eye (50, 80, 100) mm (5, 355, 0) deg, the CAD frustum wedge of
// share/targets/frustum_wedge.json (the built cad_frustum plugin) at
// world-base (162, -340, 35) mm (347, 357, 15) deg, and the built
// structured_light plugin as the sensor. Points are drawn uniformly (by
// area) on the used faces that face the sensor, in its working range, with
// Gaussian noise of the sensor's own PointCovariance; each point carries
// its true face (exact correspondences).
#pragma once

#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "robocal/scan_calibration.h"
#include "robocal/sensor_model.h"
#include "robocal/system_state.h"
#include "robocal/target_model.h"

namespace robocal::testing {

// Nominal UR3e (NOTES.md table).
RobotModel Ur3eModel();

struct ScanSceneOptions {
  std::uint64_t seed = 1;
  int num_stations = 1;
  int scans_per_station = 15;
  int points_per_scan = 400;
  double noise_m = 0.0;            // sigma of the sensor (isotropic, or along the ray at 1 m)
  bool along_ray = false;          // precision model "along_ray" instead of "isotropic"
  double offset_factor = 1.0;      // x Table 1 amplitudes
  double max_tilt_rad = 60.0 * 3.14159265358979 / 180.0;
  double min_distance_m = 0.30;    // sensor to object centre
  double max_distance_m = 0.40;
  bool sphere = false;             // every scan from one distance, looking at the centre exactly
  bool hand_eye_only = false;      // scans carry T_b_t instead of joints
  // Every scan with one orientation (looking straight down), only the
  // position varies: a degenerate pose set (hand-eye and world-base
  // translations trade off).
  bool translations_only = false;
};

struct ScanScene {
  SystemState truth;
  std::vector<ScanObservations> scans;  // faces = the true faces; T_s_w = the true pose
  std::vector<std::string> estimated;   // the default estimated set
  const PointSensor* sensor = nullptr;  // owned by the process-wide cache of this helper
  const SurfaceTarget* target = nullptr;
  double noise_m = 0.0;
};

// The sensor / target of the built plugins (cached per configuration).
const PointSensor& StructuredLightSensor(double sigma_m, bool along_ray);
const SurfaceTarget& FrustumWedgeTarget();

ScanScene MakeScanScene(const ScanSceneOptions& options);

// Appends up to `count` points drawn uniformly (by area) on the used faces
// of `target` seen from the front by a sensor at T_s_w, within its range,
// with the sensor's PointCovariance noise when `noisy`; and their faces.
void SampleFacePoints(const SurfaceTarget& target, const PointSensor& sensor, const Rigid3d& T_s_w,
                      int count, bool noisy, std::mt19937_64* rng,
                      std::vector<Eigen::Vector3d>* points_s, std::vector<int>* faces);

// Estimated offsets 0 (fixed ones at the truth); hand_eye and world_base moved from the truth by up to the given errors.
SystemState PerturbedScanStart(const ScanScene& scene, double pose_error_m,
                               double pose_error_rad, std::uint64_t seed);

// The adjustment input of a scene from `start`: its default estimated set,
// scans, the target's faces and the sensor. With `exact_faces` false the
// given faces are dropped and the points are assigned by
// NearestFaceAssignment(target, 10 mm).
ScanCalibrationInput ScanInputFor(const ScanScene& scene, const SystemState& start,
                                  bool exact_faces);

}  // namespace robocal::testing
