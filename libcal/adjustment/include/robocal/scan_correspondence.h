// Point-to-face correspondences of the 3D path (paper Section 6.2: c(l,j,k),
// the face a measured point belongs to; docs/adjustment.md "Correspondences").
//
// The adjustment re-assigns each point between its outer iterations: the
// point transformed into w with the current estimate, p_w = T_w_s g(m, i),
// goes to the nearest face used for calibration. Any spatial index can answer
// that question through FaceAssignment; NearestFaceAssignment answers it
// exactly with geometry's SurfaceIndex (an AABB tree over the triangles).
#pragma once

#include <functional>
#include <vector>

#include <Eigen/Core>

#include "robocal/scan_plane_cost.h"
#include "robocal/surface_index.h"
#include "robocal/target_model.h"

namespace robocal {

// The face (index into the faces the adjustment was given) a point p_w in w
// belongs to, or -1 to leave the point out.
using FaceAssignment = std::function<int(const Eigen::Vector3d& p_w)>;

// The planes of `faces`, same order.
std::vector<WorldPlane> PlanesOfFaces(const std::vector<SurfaceFace>& faces);

// ClosestPointOnTriangle (the point of a triangle closest to p) is geometry's,
// surface_index.h.

// Exact nearest used face: the face (index into target.Faces()) of the
// triangle closest to p_w among the faces with used_for_calibration; -1 when
// that distance exceeds max_distance_m. A SurfaceIndex (AABB tree) answers
// the queries; the function holds its own copy of the mesh.
FaceAssignment NearestFaceAssignment(const SurfaceTarget& target, double max_distance_m);

}  // namespace robocal
