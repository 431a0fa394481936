// Perspective bias of circular-mark centres (paper Section 5.6; Steger 2017,
// Section 10; docs/targets.md "Perspective bias").
//
// A circle of the plate projects to (nearly) an ellipse, but the image of the
// circle's centre is not the centre of that ellipse. The detector measures
// ellipse centres; the adjustment models projected centres pi(T_s_w p_w).
// With a current estimate of the camera and the pose, the bias
//
//   b = centre(ellipse fitted to pi(T_s_w (p_w + r (cos t, sin t, 0)))) - pi(T_s_w p_w)
//
// is computed through the full camera model (distortion included) and removed
// from the measurement: p_corrected = p_measured - b. Iterating this with the
// adjustment converges because b changes slowly with the parameters.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "robocal/rigid3.h"
#include "robocal/sensor_model.h"
#include "robocal/status.h"
#include "robocal/target_model.h"

namespace robocal {

// The bias b (pixels) of the mark `point` (its radius > 0; the circle lies in
// the plane z = 0 of w around p_w) seen by camera `sensor` with `intrinsics`
// at pose T_s_w. `boundary_points` points of the circle are projected.
// Errors: the circle is not entirely in front of the camera / not projectable.
StatusOr<Eigen::Vector2d> CircleCentreBias(const ProjectiveSensor& sensor, const double* intrinsics,
                                           const Rigid3d& T_s_w, const ControlPoint& point,
                                           int boundary_points = 64);

// Removes the bias from each observed point whose control point has a radius:
// p_i -= b. `control_points` is the target's list (looked up by id). Points
// with radius 0 (corners) or unknown ids are returned unchanged; a point whose
// bias cannot be computed is an error naming its id.
StatusOr<std::vector<ImagePoint>> CorrectCircleCentres(const ProjectiveSensor& sensor,
                                                       const double* intrinsics,
                                                       const Rigid3d& T_s_w,
                                                       const std::vector<ControlPoint>& control_points,
                                                       const std::vector<ImagePoint>& observed);

}  // namespace robocal
