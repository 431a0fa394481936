#include "robocal/scan_simulation.h"

#include <cstdio>
#include <filesystem>
#include <limits>

#include <Eigen/LU>

#include "robocal/point_cloud_io.h"
#include "robocal/surface_target_index.h"
#include "simulation_internal.h"

namespace robocal {
namespace {

// Samples on the used faces for VisibleFraction.
constexpr int kVisibilitySamples = 600;

// The point m the sensor reports for a point p_s when its true interior
// parameters are `intrinsics`: the solution of CorrectPoint(m, i) = p_s
// (Newton's method from m = p_s; CorrectPoint is the identity at the null
// parameters, so then m = p_s exactly).
Eigen::Vector3d MeasuredPoint(const PointSensor& sensor, const double* intrinsics,
                              const Eigen::Vector3d& p_s) {
  Eigen::Vector3d m = p_s;
  for (int iteration = 0; iteration < 20; ++iteration) {
    Eigen::Vector3d corrected;
    Eigen::Matrix3d d_corrected_d_m;
    sensor.CorrectPoint(intrinsics, m, &corrected, &d_corrected_d_m, nullptr);
    const Eigen::Vector3d r = corrected - p_s;
    if (r.norm() <= 1e-15 * (1.0 + p_s.norm())) break;
    m -= d_corrected_d_m.partialPivLu().solve(r);
  }
  return m;
}

}  // namespace

ScanOptions ScenarioScanOptions(const Scenario& scenario, const PointSensor& sensor,
                                const SurfaceIndex& object) {
  ScanOptions options;
  ProjectorCameraGeometry& geometry = options.geometry;
  if (scenario.image_width > 0 && scenario.image_height > 0) {
    geometry.width_px = scenario.image_width;
    geometry.height_px = scenario.image_height;
  }
  geometry.principal_u_px = 0.5 * (geometry.width_px - 1);
  geometry.principal_v_px = 0.5 * (geometry.height_px - 1);
  geometry.focal_px = scenario.scan.focal_px;
  geometry.projector_s = scenario.scan.projector_s;
  geometry.min_range_m = sensor.MinRange();
  geometry.max_range_m = sensor.MaxRange();
  geometry.max_incidence_rad = scenario.scan.max_incidence;
  geometry.pixel_stride = scenario.scan.pixel_stride;
  options.outlier_fraction = scenario.scan.outlier_fraction;
  options.outlier_range_m = scenario.scan.outlier_range;
  if (scenario.scan.table) {
    const Eigen::Vector3d& lo = object.BoxMin();
    const Eigen::Vector3d& hi = object.BoxMax();
    options.table.z_w = scenario.scan.table_z_w.value_or(lo.z());
    options.table.centre_x_w = 0.5 * (lo.x() + hi.x());
    options.table.centre_y_w = 0.5 * (lo.y() + hi.y());
    options.table.half_x = 0.5 * scenario.scan.table_size_x;
    options.table.half_y = 0.5 * scenario.scan.table_size_y;
  }
  return options;
}

StatusOr<Simulation> SimulateScans(const Scenario& scenario, const PointSensor& sensor,
                                   const SurfaceTarget& target, const SimulationOptions& options) {
  if (!(options.error_factor >= 0.0)) return Status::Error("error factor must be >= 0");
  const double noise_m = options.noise_m.value_or(scenario.noise_m);
  if (!(noise_m >= 0.0)) return Status::Error("noise must be >= 0 mm");
  const int poses = options.poses.value_or(scenario.poses.per_station);
  if (poses < 1) return Status::Error("poses must be >= 1");
  if (options.pixel_stride && *options.pixel_stride < 1) return Status::Error("pixel stride must be >= 1");

  Simulation simulation;
  simulation.noise_m = noise_m;
  std::mt19937_64 rng(options.seed);
  std::seed_seq noise_sequence{options.seed, std::uint64_t{0x6e6f697365}};
  std::mt19937_64 noise_rng(noise_sequence);
  ROBOCAL_RETURN_IF_ERROR(internal::PrepareSimulation(scenario, sensor, options, &rng, &simulation));

  const SurfaceIndex object = MakeSurfaceIndex(target);
  ScanOptions scan_options = ScenarioScanOptions(scenario, sensor, object);
  if (options.pixel_stride) scan_options.geometry.pixel_stride = *options.pixel_stride;
  scan_options.add_noise = noise_m > 0.0;
  const SurfaceSamples samples = SampleUsedFaces(object, kVisibilitySamples);
  if (samples.points_w.empty()) {
    return Status::Error(scenario.path + ": target: no face is used for calibration");
  }
  Eigen::Vector3d aim_w = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : samples.points_w) aim_w += p;
  aim_w /= static_cast<double>(samples.points_w.size());
  if (!options.cloud_folder.empty()) {
    std::error_code error;
    std::filesystem::create_directories(options.cloud_folder, error);
    if (error) return Status::Error(options.cloud_folder + ": cannot create: " + error.message());
  }

  const auto visible = [&](const Rigid3d& T_s_w) {
    return VisibleFraction(object, T_s_w, scan_options.geometry, samples) >=
           scenario.poses.min_visible_fraction;
  };
  const auto observe = [&](int k, const Rigid3d& T_s_w, Capture* capture,
                           SimulatedCapture* simulated) {
    ScanOptions one = scan_options;
    one.seed = noise_rng();
    SimulatedScan scan = SimulateScan(object, T_s_w, sensor, one);
    // Measured with the sensor's true interior parameters (e.g. a depth scale).
    const double* intrinsics =
        simulation.truth.intrinsics.empty() ? nullptr : simulation.truth.intrinsics.data();
    for (Eigen::Vector3d& p : scan.points_s) p = MeasuredPoint(sensor, intrinsics, p);
    simulated->visible_fraction = VisibleFraction(object, T_s_w, scan_options.geometry, samples);
    simulated->cloud_points = scan.points_s.size();
    capture->source = ObservationSource::kCloud;
    if (options.cloud_folder.empty()) {
      simulated->cloud_s = std::move(scan.points_s);
      return Status::Ok();
    }
    char name[64];
    std::snprintf(name, sizeof(name), "/station%d_scan%03d.ply", simulated->station, k);
    const std::string file =
        std::filesystem::absolute(options.cloud_folder + name).lexically_normal().string();
    ROBOCAL_RETURN_IF_ERROR(WritePointCloudPly(file, scan.points_s));
    capture->cloud_file = file;
    return Status::Ok();
  };
  ROBOCAL_RETURN_IF_ERROR(internal::DrawStationPoses(scenario, options, aim_w, poses, visible,
                                                     observe, &rng, &simulation));
  return simulation;
}

}  // namespace robocal
