// The final stage of the refinement (docs/matching.md "Final stage"):
// trimmed point-to-SURFACE ICP of all scan points near the object against
// the polygons of the used faces, a Gauss-Newton on the 6 pose parameters.
//
// Unknown: T_w_s. For scan point p_s, q = T_w_s * p_s and c the closest
// point of the polygons of the used faces that face the sensor
// (FaceGeometry::ClosestOnFaces), the residual is
//   r = u . (q - c),   u = n               when c is inside a face (r = h,
//                                          the signed plane distance),
//                      u = (q - c) / |q - c| when c is on a border edge
//                                          (r = |q - c| >= 0).
// Points past a face's edge are thus pulled back onto it, which the
// point-to-plane stage (point_to_plane_icp.h) cannot do: a plane does not
// end. This fixes the poses whose visible faces' normals leave a direction
// free (e.g. the tilted plane, the top and one side of the frustum: their
// normals share a plane) when the faces end in the scan where the model says:
// at an edge shared with another used face (PlanarFace::border_shared).
// Points nearest to the model's open border (beyond it the real object may
// go on unmodelled) are not used, nor those inside a face closer than
// open_border_margin to its open border (points on an unmodelled wall below
// the border project just inside it).
//
// An update (w, v) turns about the centre c0 (the used faces' centroid, so
// that rotation and translation decouple): q <- Exp(w) (q - c0) + c0 + v,
//   dr = ((q - c0) x u) . w + u . v,   J = [(q - c0) x u; u],
//   sum J J^T delta = -sum J r
// over the inliers |r| <= trim (a fixed, sigma-scaled inlier distance);
// correspondences are re-assigned every iteration. At the final pose the
// information H = sum J J^T gives the pose covariance
//   C = s^2 H^-1,  s = RMS of the inliers' r,
// whose blocks say how well the scan fixes the pose (rotation about c0 and
// translation of c0).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "face_geometry.h"
#include "robocal/rigid3.h"

namespace robocal::matching_internal {

struct SurfaceIcpSettings {
  double trim_m = 0.002;
  double open_border_margin_m = 0.0015;
  int max_iterations = 10;
  double tolerance_m = 1e-7;
  double tolerance_rad = 1e-7;
  Eigen::Vector3d centre_w = Eigen::Vector3d::Zero();
};

struct SurfaceIcpResult {
  Rigid3d T_w_s;
  int iterations = 0;
  bool converged = false;
  int inliers = 0;       // at the final pose
  int edge_inliers = 0;  // of them, nearest to a shared border edge
  double rms_m = 0.0;    // RMS of the inliers' r at the final pose
  // sqrt of the largest eigenvalue of the rotation and the translation
  // block of C (rad, m); infinite when H is singular.
  double rotation_sigma_rad = 0.0;
  double translation_sigma_m = 0.0;
};

// The points of `points_s` within `reach_m` of a used face (any side) at
// T_w_s.
std::vector<Eigen::Vector3d> PointsNearSurface(const FaceGeometry& geometry, const std::vector<Eigen::Vector3d>& points_s,
                                               const Rigid3d& T_w_s, double reach_m);

SurfaceIcpResult RefinePointToSurface(const FaceGeometry& geometry, const std::vector<Eigen::Vector3d>& points_s,
                                      const Rigid3d& initial_T_w_s, const SurfaceIcpSettings& settings);

}  // namespace robocal::matching_internal
