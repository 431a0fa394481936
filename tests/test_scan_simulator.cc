// The scan simulator (scan_simulator.h) on the CAD frustum and its table,
// and the 3D scenario paper_3d (scan_simulation.h): points on the surface
// within the noise, shadows, working range, determinism per seed.
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include <gtest/gtest.h>

#include "robocal/plugin_registry.h"
#include "robocal/scan_simulation.h"
#include "robocal/scan_simulator.h"
#include "robocal/scenario_io.h"
#include "robocal/share_files.h"
#include "robocal/surface_target_index.h"
#include "test_paths.h"

namespace robocal {
namespace {

const PluginRegistry& BuiltPlugins() {
  static const PluginRegistry registry({std::string(robocal::test_paths::BinaryDir()) + "/plugins"});
  return registry;
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::unique_ptr<SurfaceTarget> Frustum() {
  auto target = BuiltPlugins().CreateSurfaceTarget(
      "cad_frustum", ReadText(FindShareFile("targets/frustum_wedge.json").value()), "");
  return std::move(target).value();
}

std::unique_ptr<PointSensor> Sensor(double sigma_mm, const std::string& model = "isotropic") {
  const std::string config = "{\"plugin\": \"structured_light\", \"precision\": {\"model\": \"" +
                             model + "\", \"sigma_mm\": " + std::to_string(sigma_mm) + "}}";
  return BuiltPlugins().CreatePointSensor("structured_light", config).value();
}

// A sensor at `distance` from the frustum top's centre, looking at it along
// -z_w tilted by `tilt` about y_w.
Rigid3d LookingDown(double distance, double tilt) {
  const Eigen::Vector3d axis_w(std::sin(tilt), 0.0, -std::cos(tilt));
  Rigid3d T_w_s;
  T_w_s.rotation.col(2) = axis_w;
  T_w_s.rotation.col(1) = Eigen::Vector3d::UnitY();
  T_w_s.rotation.col(0) = Eigen::Vector3d::UnitY().cross(axis_w);
  T_w_s.translation = Eigen::Vector3d(0.0, 0.0, -0.02) - distance * axis_w;
  return T_w_s.Inverse();
}

ScanOptions Options(int stride) {
  ScanOptions options;
  options.geometry.pixel_stride = stride;
  options.table.z_w = -0.04;
  options.table.half_x = 0.25;
  options.table.half_y = 0.2;
  return options;
}

TEST(ScanSimulatorTest, NoiseFreePointsLieOnTheirFacesAndTheTable) {
  const auto target = Frustum();
  const auto sensor = Sensor(0.5);
  const SurfaceIndex object = MakeSurfaceIndex(*target);
  ScanOptions options = Options(4);
  options.add_noise = false;
  const Rigid3d T_s_w = LookingDown(0.45, 0.4);
  const SimulatedScan scan = SimulateScan(object, T_s_w, *sensor, options);
  ASSERT_GT(scan.points_s.size(), 10000u);
  const Rigid3d T_w_s = T_s_w.Inverse();
  int on_object = 0;
  for (size_t k = 0; k < scan.points_s.size(); ++k) {
    const Eigen::Vector3d p_w = T_w_s * scan.points_s[k];
    if (scan.surface[k] == kTableSurface) {
      EXPECT_NEAR(p_w.z(), -0.04, 1e-12);
      continue;
    }
    ASSERT_GE(scan.surface[k], 0);
    ++on_object;
    const SurfaceFace& face = target->Faces()[scan.surface[k]];
    // The face's plane is fitted to CAD vertices rounded to 1e-7 m; the
    // triangle itself holds the point to the rounding of the ray cast.
    EXPECT_NEAR(face.normal_w.dot(p_w) - face.offset_m, 0.0, 1e-8);
    EXPECT_LT(object.Closest(p_w)->distance, 1e-10);
  }
  EXPECT_GT(on_object, 1000);
  EXPECT_EQ(scan.rays, static_cast<long long>(486 * 300));
  EXPECT_EQ(scan.rays, static_cast<long long>(scan.points_s.size()) + scan.missed +
                           scan.out_of_range + scan.grazing + scan.shadowed);
}

TEST(ScanSimulatorTest, NoiseHasTheSensorsSigmaOverManySeeds) {
  const auto target = Frustum();
  const SurfaceIndex object = MakeSurfaceIndex(*target);
  const Rigid3d T_s_w = LookingDown(0.45, 0.3);
  const Rigid3d T_w_s = T_s_w.Inverse();
  for (double sigma_mm : {0.2, 1.0}) {
    const auto sensor = Sensor(sigma_mm);
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
      ScanOptions options = Options(8);
      options.seed = seed;
      const SimulatedScan scan = SimulateScan(object, T_s_w, *sensor, options);
      // Isotropic noise: the distance to the plane is N(0, sigma^2).
      double sum = 0.0;
      int n = 0;
      for (size_t k = 0; k < scan.points_s.size(); ++k) {
        if (scan.surface[k] < 0) continue;
        const SurfaceFace& face = target->Faces()[scan.surface[k]];
        const double d = face.normal_w.dot(T_w_s * scan.points_s[k]) - face.offset_m;
        sum += d * d;
        ++n;
      }
      ASSERT_GT(n, 500);
      const double rms_mm = std::sqrt(sum / n) * 1e3;
      // sigma of the RMS estimate ~ sigma / sqrt(2n) < 3 % here.
      EXPECT_NEAR(rms_mm / sigma_mm, 1.0, 0.1) << "seed " << seed;
    }
  }
}

TEST(ScanSimulatorTest, ShadowsAreWhereTheProjectorIsOccluded) {
  const auto target = Frustum();
  const auto sensor = Sensor(0.5);
  const SurfaceIndex object = MakeSurfaceIndex(*target);
  ScanOptions options = Options(4);
  options.add_noise = false;
  options.geometry.max_incidence_rad = 89.0 * M_PI / 180.0;
  // A long baseline makes the frustum cast a shadow on the tilted plane and table.
  options.geometry.projector_s = Eigen::Vector3d(0.3, 0.0, 0.0);
  const Rigid3d T_s_w = LookingDown(0.4, 0.0);
  const SimulatedScan scan = SimulateScan(object, T_s_w, *sensor, options);
  EXPECT_GT(scan.shadowed, 100);
  // Brute force: no measured point has a triangle between it and the projector.
  const Rigid3d T_w_s = T_s_w.Inverse();
  const Eigen::Vector3d projector_w = T_w_s * options.geometry.projector_s;
  for (size_t k = 0; k < scan.points_s.size(); k += 7) {
    const Eigen::Vector3d q = T_w_s * scan.points_s[k];
    const auto hit = object.Raycast(q, projector_w - q, 1e-6, 1.0);
    EXPECT_FALSE(hit.has_value()) << "point " << k << " lies in the projector's shadow";
  }
  // Without the projector offset there is no shadow from straight above.
  options.geometry.projector_s = Eigen::Vector3d::Zero();
  EXPECT_EQ(SimulateScan(object, T_s_w, *sensor, options).shadowed, 0);
}

TEST(ScanSimulatorTest, NoPointsOutsideTheWorkingRangeOrAtGrazingAngles) {
  const auto target = Frustum();
  const auto sensor = Sensor(0.5);
  const SurfaceIndex object = MakeSurfaceIndex(*target);
  ScanOptions options = Options(6);
  options.geometry.min_range_m = 0.42;
  options.geometry.max_range_m = 0.47;
  const SimulatedScan scan = SimulateScan(object, LookingDown(0.45, 0.5), *sensor, options);
  ASSERT_GT(scan.points_s.size(), 100u);
  EXPECT_GT(scan.out_of_range, 0);
  for (const Eigen::Vector3d& p : scan.points_s) {
    EXPECT_GE(p.z(), 0.42 - 0.005);  // 0.5 mm noise
    EXPECT_LE(p.z(), 0.47 + 0.005);
  }
  // Too far: nothing.
  EXPECT_EQ(SimulateScan(object, LookingDown(1.5, 0.0), *sensor, Options(8)).points_s.size(), 0u);
  // A steep view with a tight incidence limit loses the faces turned away.
  ScanOptions strict = Options(6);
  strict.geometry.max_incidence_rad = 20.0 * M_PI / 180.0;
  const SimulatedScan steep = SimulateScan(object, LookingDown(0.45, 0.6), *sensor, strict);
  EXPECT_GT(steep.grazing, 0);
}

TEST(ScanSimulatorTest, DeterministicPerSeedWhateverTheThreads) {
  const auto target = Frustum();
  const auto sensor = Sensor(0.5, "along_ray");
  const SurfaceIndex object = MakeSurfaceIndex(*target);
  ScanOptions options = Options(8);
  options.outlier_fraction = 0.01;
  options.seed = 42;
  options.threads = 1;
  const SimulatedScan one = SimulateScan(object, LookingDown(0.45, 0.3), *sensor, options);
  options.threads = 3;
  const SimulatedScan three = SimulateScan(object, LookingDown(0.45, 0.3), *sensor, options);
  ASSERT_EQ(one.points_s.size(), three.points_s.size());
  EXPECT_EQ(one.points_s, three.points_s);
  EXPECT_EQ(one.surface, three.surface);
  int outliers = 0;
  for (int s : one.surface) outliers += s == kOutlierSurface;
  EXPECT_GT(outliers, 0);
  options.seed = 43;
  EXPECT_NE(SimulateScan(object, LookingDown(0.45, 0.3), *sensor, options).points_s, one.points_s);
}

TEST(ScanSimulationTest, Paper3dScenarioGivesCloudCapturesOnTheTrueSurface) {
  const auto scenario = LoadScenario("paper_3d", BuiltPlugins());
  ASSERT_TRUE(scenario.ok()) << scenario.message();
  ASSERT_TRUE(scenario->surface_target);
  const auto target = Frustum();
  const auto sensor = Sensor(0.5);
  SimulationOptions options;
  options.seed = 3;
  options.poses = 4;
  options.pixel_stride = 8;
  options.noise_m = 0.0;
  const auto simulation = SimulateScans(*scenario, *sensor, *target, options);
  ASSERT_TRUE(simulation.ok()) << simulation.message();
  ASSERT_EQ(simulation->captures.size(), 4u);
  ASSERT_EQ(simulation->dataset.stations.size(), 1u);
  const SurfaceIndex object = MakeSurfaceIndex(*target);
  for (const SimulatedCapture& capture : simulation->captures) {
    EXPECT_LE(capture.tilt, 60.0 * M_PI / 180.0 + 1e-9);
    EXPECT_GE(capture.visible_fraction, 0.3);
    ASSERT_GT(capture.cloud_s.size(), 1000u);
    EXPECT_EQ(capture.cloud_points, capture.cloud_s.size());
    // Noise off: every point on the object or the table, except the outliers.
    const Rigid3d T_w_s = capture.T_s_w.Inverse();
    size_t off_surface = 0;
    for (const Eigen::Vector3d& p_s : capture.cloud_s) {
      const Eigen::Vector3d p_w = T_w_s * p_s;
      if (std::abs(p_w.z() + 0.04) > 1e-9 && object.Closest(p_w)->distance > 1e-9) ++off_surface;
    }
    EXPECT_LT(off_surface, capture.cloud_s.size() / 200) << "outliers at 0.1 %";
  }
  for (const Capture& capture : simulation->dataset.stations[0].captures) {
    EXPECT_EQ(capture.source, ObservationSource::kCloud);
  }
  // The same seed gives the same captures.
  const auto again = SimulateScans(*scenario, *sensor, *target, options);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->captures[2].joints, simulation->captures[2].joints);
  EXPECT_EQ(again->captures[2].cloud_s, simulation->captures[2].cloud_s);
}

}  // namespace
}  // namespace robocal
