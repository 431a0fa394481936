#include "point_to_plane_icp.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

namespace robocal::matching_internal {

double Median(std::vector<double>* values) {
  if (values->empty()) return 0.0;
  const size_t middle = values->size() / 2;
  std::nth_element(values->begin(), values->begin() + middle, values->end());
  return (*values)[middle];
}

IcpResult RefinePointToPlane(const FaceGeometry& geometry, const std::vector<Eigen::Vector3d>& points_s,
                             const Rigid3d& initial_T_w_s, const IcpSettings& settings) {
  IcpResult result;
  result.T_w_s = initial_T_w_s;
  const size_t n = points_s.size();
  std::vector<NearestFace> nearest(n);
  std::vector<Eigen::Vector3d> q(n);
  std::vector<double> distances;
  distances.reserve(n);
  double trim = settings.first_max_distance_m;
  for (int iteration = 0; iteration <= settings.max_iterations; ++iteration) {
    distances.clear();
    for (size_t i = 0; i < n; ++i) {
      q[i] = result.T_w_s * points_s[i];
      nearest[i] = geometry.Nearest(q[i]);
      if (nearest[i].inside && nearest[i].border_distance_m >= settings.border_margin_m &&
          nearest[i].distance_m < settings.first_max_distance_m) {
        distances.push_back(nearest[i].distance_m);
      }
    }
    if (iteration > 0) trim = std::max(settings.min_trim_m, settings.trim_factor * Median(&distances));
    Eigen::Matrix<double, 6, 6> normal = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> gradient = Eigen::Matrix<double, 6, 1>::Zero();
    double sum_r2 = 0.0;
    int inliers = 0;
    for (size_t i = 0; i < n; ++i) {
      if (nearest[i].face < 0 || !nearest[i].inside || nearest[i].distance_m > trim ||
          nearest[i].border_distance_m < settings.border_margin_m) {
        continue;
      }
      const PlanarFace& face = geometry.faces()[nearest[i].face];
      if (face.normal_w.dot(q[i] - result.T_w_s.translation) >= 0.0) continue;  // back side
      const double r = face.normal_w.dot(q[i]) - face.offset_m;
      Eigen::Matrix<double, 6, 1> j;
      j << q[i].cross(face.normal_w), face.normal_w;
      normal.selfadjointView<Eigen::Lower>().rankUpdate(j);
      gradient += j * r;
      sum_r2 += r * r;
      ++inliers;
    }
    result.inliers = inliers;
    result.trim_m = trim;
    result.rms_m = inliers > 0 ? std::sqrt(sum_r2 / inliers) : 0.0;
    if (inliers < 6 || iteration == settings.max_iterations) break;
    normal = normal.selfadjointView<Eigen::Lower>();
    const Eigen::Matrix<double, 6, 1> delta = normal.ldlt().solve(-gradient);
    if (!delta.allFinite()) break;
    const Eigen::Vector3d w = delta.head<3>();
    const double angle = w.norm();
    Rigid3d update;
    if (angle > 0.0) update.rotation = Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
    update.translation = delta.tail<3>();
    result.T_w_s = update * result.T_w_s;
    result.iterations = iteration + 1;
    if (angle < settings.tolerance_rad && delta.tail<3>().norm() < settings.tolerance_m) {
      result.converged = true;
      // Statistics at the final pose, with the last inlier distance.
      distances.clear();
      sum_r2 = 0.0;
      inliers = 0;
      for (size_t i = 0; i < n; ++i) {
        const Eigen::Vector3d qi = result.T_w_s * points_s[i];
        const NearestFace f = geometry.Nearest(qi);
        if (f.face < 0 || !f.inside || f.distance_m > trim || f.border_distance_m < settings.border_margin_m) {
          continue;
        }
        const PlanarFace& face = geometry.faces()[f.face];
        if (face.normal_w.dot(qi - result.T_w_s.translation) >= 0.0) continue;
        const double r = face.normal_w.dot(qi) - face.offset_m;
        sum_r2 += r * r;
        ++inliers;
      }
      result.inliers = inliers;
      result.rms_m = inliers > 0 ? std::sqrt(sum_r2 / inliers) : 0.0;
      break;
    }
  }
  return result;
}

}  // namespace robocal::matching_internal
