// Helpers shared by the halcon_circles tests (halcon_circles_test_util.h).
#include "halcon_circles_test_util.h"

#include <cmath>
#include <map>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "plugin_test_util.h"
#include "robocal/circle_bias.h"
#include "robocal/file_io.h"
#include "robocal/homography_renderer.h"
#include "robocal/pinhole_sensor.h"
#include "test_paths.h"

namespace robocal::circle_test {

Rigid3d LookAt(const Eigen::Vector3d& target_w, double distance, double tilt, double roll, double side) {
  const Eigen::Vector3d z_s(0.0, std::sin(tilt), -side * std::cos(tilt));
  const Eigen::Vector3d x_s(1.0, 0.0, 0.0);
  const Eigen::Vector3d y_s = z_s.cross(x_s);
  Eigen::Matrix3d r_w_s;
  r_w_s << x_s, y_s, z_s;
  r_w_s = r_w_s * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Rigid3d T_w_s(r_w_s, target_w - distance * z_s);
  return T_w_s.Inverse();
}

std::unique_ptr<PointTarget> LoadTarget(const std::string& file) {
  std::string error;
  const PluginInfo* info = testing::LoadBuiltPlugin("halcon_circles", &error);
  if (info == nullptr) ADD_FAILURE() << error;
  if (info == nullptr) return nullptr;
  StatusOr<std::string> text = ReadTextFile(std::string(robocal::test_paths::DataDir()) + "/../../share/targets/" + file);
  if (!text.ok()) ADD_FAILURE() << text.message();
  if (!text.ok()) return nullptr;
  std::unique_ptr<TargetModel> created(info->create_target(*text, "", &error));
  if (!created) ADD_FAILURE() << error;
  std::unique_ptr<PointTarget> target = TakePointTarget(&created);
  if (created && !target) ADD_FAILURE() << "halcon_circles is not a point target";
  return target;
}

GrayImage Render(const PointTarget& target, const Scene& scene, int supersampling) {
  HomographyRenderOptions options;
  options.width = scene.width;
  options.height = scene.height;
  options.supersampling = supersampling;
  const std::vector<double> k = scene.Intrinsics();
  return RenderThroughHomography(target, PinholeHomography(k[0], k[1], k[2], scene.T_s_w), options);
}

Errors Compare(const PointTarget& target, const Scene& scene, const Detection& detection) {
  const PinholeSensor sensor;
  const std::vector<double> k = scene.Intrinsics();
  Errors e;
  std::map<int, ControlPoint> by_id;
  for (const ControlPoint& cp : target.ControlPoints()) by_id[cp.id] = cp;
  const StatusOr<std::vector<ImagePoint>> corrected =
      CorrectCircleCentres(sensor, k.data(), scene.T_s_w, target.ControlPoints(), detection.points);
  EXPECT_TRUE(corrected.ok()) << corrected.message();
  if (!corrected.ok()) return e;
  double sum_raw = 0.0, sum_corrected = 0.0;
  for (size_t i = 0; i < detection.points.size(); ++i) {
    const ControlPoint& cp = by_id.at(detection.points[i].id);
    Eigen::Vector2d truth;
    sensor.Project(k.data(), scene.T_s_w * cp.p_w, &truth, nullptr, nullptr);
    const Eigen::Vector2d bias = *CircleCentreBias(sensor, k.data(), scene.T_s_w, cp);
    sum_raw += (detection.points[i].p_i - (truth + bias)).squaredNorm();
    const Eigen::Vector2d d = (*corrected)[i].p_i - truth;
    e.mean_corrected += d;
    sum_corrected += d.squaredNorm();
    e.max_corrected = std::max(e.max_corrected, d.norm());
    ++e.matched;
  }
  if (e.matched > 0) {
    e.rms_raw = std::sqrt(sum_raw / e.matched);
    e.rms_corrected = std::sqrt(sum_corrected / e.matched);
    e.mean_corrected /= e.matched;
  }
  return e;
}

std::vector<Eigen::Vector2d> ProjectedOutline(const Scene& scene, const ControlPoint& cp, int vertices) {
  const PinholeSensor sensor;
  const std::vector<double> k = scene.Intrinsics();
  std::vector<Eigen::Vector2d> outline;
  for (int i = 0; i < vertices; ++i) {
    const double t = 2.0 * M_PI * i / vertices;
    const Eigen::Vector3d p_w = cp.p_w + cp.radius * Eigen::Vector3d(std::cos(t), std::sin(t), 0.0);
    Eigen::Vector2d p = Eigen::Vector2d::Constant(-1e9);
    sensor.Project(k.data(), scene.T_s_w * p_w, &p, nullptr, nullptr);
    outline.push_back(p);
  }
  return outline;
}

}  // namespace robocal::circle_test
