#include "robocal/circle_bias.h"

#include <cmath>
#include <string>
#include <unordered_map>

#include "robocal/ellipse_fit.h"

namespace robocal {

StatusOr<Eigen::Vector2d> CircleCentreBias(const ProjectiveSensor& sensor, const double* intrinsics,
                                           const Rigid3d& T_s_w, const ControlPoint& point,
                                           int boundary_points) {
  ROBOCAL_CHECK(point.radius > 0.0, "control point " << point.id << " has no radius");
  ROBOCAL_CHECK(boundary_points >= 6, "need at least 6 boundary points");
  Eigen::Vector2d centre_i;
  if (!sensor.Project(intrinsics, T_s_w * point.p_w, &centre_i, nullptr, nullptr)) {
    return Status::Error("circle " + std::to_string(point.id) + ": centre not projectable");
  }
  std::vector<Eigen::Vector2d> boundary_i;
  boundary_i.reserve(boundary_points);
  for (int k = 0; k < boundary_points; ++k) {
    const double t = 2.0 * M_PI * k / boundary_points;
    const Eigen::Vector3d p_w =
        point.p_w + point.radius * Eigen::Vector3d(std::cos(t), std::sin(t), 0.0);
    Eigen::Vector2d p_i;
    if (!sensor.Project(intrinsics, T_s_w * p_w, &p_i, nullptr, nullptr)) {
      return Status::Error("circle " + std::to_string(point.id) +
                           ": boundary not projectable (behind the camera or out of the "
                           "distortion's range)");
    }
    boundary_i.push_back(p_i);
  }
  const std::optional<Ellipse> ellipse = FitEllipse(boundary_i);
  if (!ellipse) {
    return Status::Error("circle " + std::to_string(point.id) + ": projected boundary is not an ellipse");
  }
  return Eigen::Vector2d(ellipse->centre - centre_i);
}

StatusOr<std::vector<ImagePoint>> CorrectCircleCentres(const ProjectiveSensor& sensor,
                                                       const double* intrinsics,
                                                       const Rigid3d& T_s_w,
                                                       const std::vector<ControlPoint>& control_points,
                                                       const std::vector<ImagePoint>& observed) {
  std::unordered_map<int, const ControlPoint*> by_id;
  for (const ControlPoint& cp : control_points) by_id[cp.id] = &cp;
  std::vector<ImagePoint> corrected = observed;
  for (ImagePoint& p : corrected) {
    const auto it = by_id.find(p.id);
    if (it == by_id.end() || it->second->radius <= 0.0) continue;
    StatusOr<Eigen::Vector2d> bias = CircleCentreBias(sensor, intrinsics, T_s_w, *it->second);
    if (!bias.ok()) return bias.status();
    p.p_i -= *bias;
  }
  return corrected;
}

}  // namespace robocal
