// Random scans of the paper-3d kind for the matching tests and `robocal bench
// scan-matching`: the scan simulator of libcal/simulation (scan_simulator.h,
// ray casting with a projector-camera geometry, shadows, grazing faces,
// working range, table, noise, outliers) from random sensor poses drawn as
// the paper-3d scenario draws them (share/scenarios/paper_3d.json "poses"):
//
//   optical axis v_w = (sin t cos f, sin t sin f, -cos t), cos t uniform in
//   [cos max_tilt, 1], f uniform; the sensor centre C_w = a_w - D v_w with
//   D uniform in [min_distance, max_distance], a_w the used faces' centroid
//   plus a uniform +-aim_jitter in x_w, y_w; a uniform roll about v_w.
//
// A pose is drawn again until at least min_visible_fraction of the used
// faces would be measured (VisibleFraction). No robot is involved: the
// matching only sees T_s_w. Deterministic for a seed.
#pragma once

#include <cstdint>
#include <random>

#include "robocal/rigid3.h"
#include "robocal/scan_simulator.h"
#include "robocal/scenario_io.h"
#include "robocal/sensor_model.h"
#include "robocal/surface_index.h"

namespace robocal::testing {

struct ScanView {
  Rigid3d T_s_w;
  double visible_fraction = 0.0;  // of the used faces' area, VisibleFraction
  SimulatedScan scan;
  int ObjectPoints() const;
};

// The scan simulator set up as for a scenario (ScenarioScanOptions: its
// geometry, table, outliers) and the pose sampling of that scenario.
class ScanViewGenerator {
 public:
  // `object`, `sensor` must outlive the generator; `scenario` is copied.
  ScanViewGenerator(const Scenario& scenario, const SurfaceIndex& object, const PointSensor& sensor);

  ScanOptions& scan_options() { return options_; }
  PoseSampling& sampling() { return sampling_; }

  // The sensor pose and scan of `seed` (noise and outliers from its own
  // stream seeded by `seed`).
  ScanView Draw(std::uint64_t seed) const;
  Rigid3d DrawPose(std::mt19937_64* rng, double* visible_fraction) const;

 private:
  const SurfaceIndex& object_;
  const PointSensor& sensor_;
  ScanOptions options_;
  PoseSampling sampling_;
  SurfaceSamples samples_;
  Eigen::Vector3d aim_w_ = Eigen::Vector3d::Zero();
};

}  // namespace robocal::testing
