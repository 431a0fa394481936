// Pose of a calibration target from one image (PnP): the project's one PnP,
// used by the initialisation (paper Section 5.4) and the evaluation (Section
// 7.1, steps 5 and 10).
//
// Start: OpenCV solvePnP (SOLVEPNP_SQPNP) on the
// undistorted image rays (Unproject, z = 1) with an identity camera matrix.
// Refinement: Gauss-Newton on the pixel residuals
//   r_k = pi(T_s_w * p_w,k, i) - p_k,
// with the left perturbation T_s_w <- exp([w]x, v) T_s_w, so that
//   d p_s / d(v, w) = [I | -[p_s]x],   d r / d(v, w) = d pi / d p_s * [I | -[p_s]x],
// until a step moves the pose by less than 1e-12 (rad, and m relative to |t|).
#pragma once

#include <vector>

#include "robocal/rigid3.h"
#include "robocal/sensor_model.h"
#include "robocal/status.h"
#include "robocal/target_model.h"

namespace robocal {

// The pixel of p_w seen from T_s_w and d pixel / d(v, w) of the left
// perturbation above (2 x 6, translation part first). False when p_w leaves
// the sensor's domain.
bool ProjectWithPoseJacobian(const ProjectiveSensor& sensor, const std::vector<double>& intrinsics,
                             const Rigid3d& T_s_w, const Eigen::Vector3d& p_w,
                             Eigen::Vector2d* pixel, Eigen::Matrix<double, 2, 6>* d_pixel_d_delta);

// T_s_w (p_s = T_s_w p_w) from the observed pixels of `control_points` (matched
// by id). Errors: fewer than 4 points with known ids and computable rays,
// PnP fails, or the refinement leaves the sensor's domain.
StatusOr<Rigid3d> EstimatePlatePose(const ProjectiveSensor& sensor, const std::vector<double>& intrinsics,
                                    const std::vector<ImagePoint>& observed,
                                    const std::vector<ControlPoint>& control_points);

}  // namespace robocal
