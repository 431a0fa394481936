// Start poses for the global matching anchored on the object's largest used
// face (docs/matching.md "Global matching", step 5): a second source of
// hypotheses beside FPFH + SampleConsensusPrerejective, for views where the
// descriptors of a partly seen, nearly symmetric object mislead.
//
// The largest plane P of the scan voxels left after the table removal
// (RANSAC, normal n_s turned towards the sensor) is taken as the anchor face
// F (outward normal n_w, centroid c_w). That fixes two rotation angles and
// the distance along n_s:
//   R(theta) = Rot(n_s, theta) * R0,   R0 n_w = n_s (the shortest turn),
//   t(theta, u, v) = m_s + u e1 + v e2 - R(theta) c_w,
// m_s the centroid of P's points, (e1, e2) an orthonormal basis of P; theta
// on a grid over the full turn, (u, v) on a grid of in-plane offsets (the
// visible part of F need not be centred on c_w). Each start is scored on a
// subset of the voxels by
//   score = #(points within inlier distance of a used face facing the sensor)
//           - 2 #(points the object at that pose would hide)
// and the best few, far enough apart, are returned for the ICP.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "face_geometry.h"
#include "robocal/rigid3.h"

namespace robocal::matching_internal {

struct PlaneAnchorSettings {
  double plane_distance_m = 0.003;  // RANSAC inlier distance of P
  int min_plane_points = 30;        // P needs this many voxels
  int yaw_steps = 36;               // theta every 10 deg
  double offset_step_m = 0.015;     // (u, v) in {-2..2} steps
  int offset_steps = 2;
  int score_points = 400;           // voxels the score is computed on
  double inlier_distance_m = 0.003;
  int starts = 4;                   // returned
  unsigned seed = 1;
};

// The start poses T_w_s, best first (empty when no plane is found).
std::vector<Rigid3d> PlaneAnchoredStarts(const FaceGeometry& geometry,
                                         const std::vector<Eigen::Vector3d>& voxels_s,
                                         const PlaneAnchorSettings& settings);

}  // namespace robocal::matching_internal
