// Trimmed point-to-plane ICP of scan points against the used faces: a small
// Gauss-Newton on the 6 pose parameters (docs/matching.md "Refinement").
//
// Unknown: T_w_s, the scan in the object frame. For scan point p_s with
// q = T_w_s * p_s and its nearest face (n, o), the residual is the signed
// plane distance
//   r = n . q - o.
// An update (w, v) (rotation vector, translation, applied in w:
// T_w_s <- (Exp(w), v) * T_w_s) changes it to first order by
//   dr = (q x n) . w + n . v,
// so each iteration solves  sum J J^T delta = -sum J r,  J = [q x n; n],
// over the inliers: points on a face that faces the sensor (n . (q - o_w) < 0,
// o_w the sensor's origin in w; the back of a face cannot be measured) and
// that project into their face's polygon at least
// border_margin from its border (not beside it, e.g. on an unmodelled side
// of the object, whose points project just inside the edge) and whose distance
// is below the first iteration's max_distance, later below
//   max(min_trim, trim_factor * median distance).
// Correspondences (the nearest face) are re-assigned every iteration.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "face_geometry.h"
#include "robocal/rigid3.h"

namespace robocal::matching_internal {

struct IcpSettings {
  double first_max_distance_m = 0.02;
  double trim_factor = 3.0;
  double min_trim_m = 0.001;
  double border_margin_m = 0.0015;
  int max_iterations = 40;
  double tolerance_m = 1e-7;
  double tolerance_rad = 1e-7;
};

struct IcpResult {
  Rigid3d T_w_s;
  int iterations = 0;
  int inliers = 0;          // of the last iteration
  double rms_m = 0.0;       // RMS plane distance of the last inliers
  double trim_m = 0.0;      // inlier distance of the last iteration
  bool converged = false;
};

IcpResult RefinePointToPlane(const FaceGeometry& geometry, const std::vector<Eigen::Vector3d>& points_s,
                             const Rigid3d& initial_T_w_s, const IcpSettings& settings);

// Median of the values (the vector is reordered); 0 for none.
double Median(std::vector<double>* values);

}  // namespace robocal::matching_internal
