#include "point_to_surface_icp.h"

#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

namespace robocal::matching_internal {
namespace {

// sqrt of the largest eigenvalue of a 3x3 block of a covariance.
double LargestSigma(const Eigen::Matrix3d& block) {
  return std::sqrt(std::max(0.0, Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(block).eigenvalues()(2)));
}

}  // namespace

std::vector<Eigen::Vector3d> PointsNearSurface(const FaceGeometry& geometry, const std::vector<Eigen::Vector3d>& points_s,
                                               const Rigid3d& T_w_s, double reach_m) {
  std::vector<Eigen::Vector3d> near;
  const std::vector<char> every_face;
  for (const Eigen::Vector3d& p_s : points_s) {
    if (geometry.ClosestOnFaces(T_w_s * p_s, every_face).distance_m <= reach_m) near.push_back(p_s);
  }
  return near;
}

SurfaceIcpResult RefinePointToSurface(const FaceGeometry& geometry, const std::vector<Eigen::Vector3d>& points_s,
                                      const Rigid3d& initial_T_w_s, const SurfaceIcpSettings& settings) {
  SurfaceIcpResult result;
  result.T_w_s = initial_T_w_s;
  const Eigen::Vector3d& c0 = settings.centre_w;
  const std::vector<PlanarFace>& faces = geometry.faces();
  std::vector<char> facing(faces.size(), 0);
  Eigen::Matrix<double, 6, 6> information;
  for (int iteration = 0;; ++iteration) {
    // A plane n . x = offset faces the sensor at o_w when n . o_w > offset
    // (the same for every point of the plane).
    const Eigen::Vector3d origin_w = result.T_w_s.translation;
    for (size_t k = 0; k < faces.size(); ++k) facing[k] = faces[k].normal_w.dot(origin_w) > faces[k].offset_m;
    information.setZero();
    Eigen::Matrix<double, 6, 1> gradient = Eigen::Matrix<double, 6, 1>::Zero();
    double sum_r2 = 0.0;
    int inliers = 0, edge_inliers = 0;
    for (const Eigen::Vector3d& p_s : points_s) {
      const Eigen::Vector3d q = result.T_w_s * p_s;
      const SurfacePoint c = geometry.ClosestOnFaces(q, facing);
      if (c.face < 0 || c.distance_m > settings.trim_m) continue;
      if (!c.inside && !c.shared_edge) continue;  // beyond the model's open border
      if (c.inside && c.open_border_distance_m < settings.open_border_margin_m) continue;
      Eigen::Vector3d u;
      double r;
      if (c.inside) {
        u = faces[c.face].normal_w;
        r = u.dot(q) - faces[c.face].offset_m;
      } else {
        if (c.distance_m <= 0.0) continue;  // exactly on the edge: no direction
        u = (q - c.closest_w) / c.distance_m;
        r = c.distance_m;
        ++edge_inliers;
      }
      Eigen::Matrix<double, 6, 1> j;
      j << (q - c0).cross(u), u;
      information.selfadjointView<Eigen::Lower>().rankUpdate(j);
      gradient += j * r;
      sum_r2 += r * r;
      ++inliers;
    }
    information = information.selfadjointView<Eigen::Lower>();
    result.inliers = inliers;
    result.edge_inliers = edge_inliers;
    result.rms_m = inliers > 0 ? std::sqrt(sum_r2 / inliers) : 0.0;
    if (inliers < 6 || iteration >= settings.max_iterations) break;
    const Eigen::Matrix<double, 6, 1> delta = information.ldlt().solve(-gradient);
    if (!delta.allFinite()) break;
    const Eigen::Vector3d w = delta.head<3>();
    const double angle = w.norm();
    Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
    if (angle > 0.0) rotation = Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
    // q <- R (q - c0) + c0 + v.
    const Rigid3d update(rotation, c0 - rotation * c0 + delta.tail<3>());
    result.T_w_s = update * result.T_w_s;
    result.iterations = iteration + 1;
    if (angle < settings.tolerance_rad && delta.tail<3>().norm() < settings.tolerance_m) {
      // The figures of this last pass stand for the final pose (it moved by
      // less than the tolerance).
      result.converged = true;
      break;
    }
  }
  result.rotation_sigma_rad = result.translation_sigma_m = std::numeric_limits<double>::infinity();
  if (result.inliers >= 6) {
    // C = s^2 H^-1; a singular H (a direction the scan does not fix) gives
    // infinite sigmas.
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eigen(information);
    const auto& values = eigen.eigenvalues();
    if (values(0) > 1e-12 * values(5)) {
      const Eigen::Matrix<double, 6, 6> covariance = result.rms_m * result.rms_m * eigen.eigenvectors() *
                                                     values.cwiseInverse().asDiagonal() *
                                                     eigen.eigenvectors().transpose();
      result.rotation_sigma_rad = LargestSigma(covariance.topLeftCorner<3, 3>());
      result.translation_sigma_m = LargestSigma(covariance.bottomRightCorner<3, 3>());
    }
  }
  return result;
}

}  // namespace robocal::matching_internal
