#include "synthetic_scan_views.h"

#include <cmath>
#include <stdexcept>

#include "robocal/scan_simulation.h"

namespace robocal::testing {

int ScanView::ObjectPoints() const {
  int count = 0;
  for (const int s : scan.surface) count += s >= 0 ? 1 : 0;
  return count;
}

ScanViewGenerator::ScanViewGenerator(const Scenario& scenario, const SurfaceIndex& object,
                                     const PointSensor& sensor)
    : object_(object),
      sensor_(sensor),
      options_(ScenarioScanOptions(scenario, sensor, object)),
      sampling_(scenario.poses),
      samples_(SampleUsedFaces(object, 2000)) {
  for (const Eigen::Vector3d& p : samples_.points_w) aim_w_ += p;
  aim_w_ /= static_cast<double>(samples_.points_w.size());
}

Rigid3d ScanViewGenerator::DrawPose(std::mt19937_64* rng, double* visible_fraction) const {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int attempt = 0; attempt < 10000; ++attempt) {
    const double cos_tilt = 1.0 - unit(*rng) * (1.0 - std::cos(sampling_.max_tilt));
    const double sin_tilt = std::sqrt(std::max(0.0, 1.0 - cos_tilt * cos_tilt));
    const double azimuth = 2.0 * M_PI * unit(*rng);
    const double roll = 2.0 * M_PI * unit(*rng);
    const double distance =
        sampling_.min_distance + unit(*rng) * (sampling_.max_distance - sampling_.min_distance);
    const Eigen::Vector3d aim_w =
        aim_w_ + Eigen::Vector3d(sampling_.aim_jitter * (2.0 * unit(*rng) - 1.0),
                                 sampling_.aim_jitter * (2.0 * unit(*rng) - 1.0), 0.0);
    const Eigen::Vector3d axis_w(sin_tilt * std::cos(azimuth), sin_tilt * std::sin(azimuth), -cos_tilt);
    Eigen::Vector3d x0 = axis_w.cross(Eigen::Vector3d::UnitY());
    if (x0.norm() < 1e-6) x0 = axis_w.cross(Eigen::Vector3d::UnitX());
    x0.normalize();
    const Eigen::Vector3d y0 = axis_w.cross(x0);
    Rigid3d T_w_s;
    T_w_s.rotation.col(0) = std::cos(roll) * x0 + std::sin(roll) * y0;
    T_w_s.rotation.col(1) = axis_w.cross(T_w_s.rotation.col(0));
    T_w_s.rotation.col(2) = axis_w;
    T_w_s.translation = aim_w - distance * axis_w;
    const Rigid3d T_s_w = T_w_s.Inverse();
    const double visible = VisibleFraction(object_, T_s_w, options_.geometry, samples_);
    if (visible >= sampling_.min_visible_fraction) {
      *visible_fraction = visible;
      return T_s_w;
    }
  }
  throw std::runtime_error("ScanViewGenerator: no pose with enough of the object in view");
}

ScanView ScanViewGenerator::Draw(std::uint64_t seed) const {
  std::mt19937_64 rng(seed);
  ScanView view;
  view.T_s_w = DrawPose(&rng, &view.visible_fraction);
  ScanOptions options = options_;
  options.seed = seed;
  view.scan = SimulateScan(object_, view.T_s_w, sensor_, options);
  return view;
}

}  // namespace robocal::testing
