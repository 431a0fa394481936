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
#include <memory>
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

// The faces of a mesh as polygons in their planes (the triangles of each face
// and the edges of its boundary: the triangle edges that no other triangle
// of the same face shares), for the interior rule below.
class FacePolygons {
 public:
  explicit FacePolygons(const SurfaceIndex& index);

  // How far inside face `face` the projection q = p - (n . p - o) n of p_w
  // onto the face's plane lies: the distance from q to the nearest boundary
  // edge when q is inside the face's triangles, minus that distance when it
  // is outside (metres).
  double InteriorDepth(int face, const Eigen::Vector3d& p_w) const;

  // Largest |cot theta| over the pairs of faces that share an edge, theta the
  // angle between their normals (sin theta floored at 0.1); 0 without such a pair.
  double LargestEdgeCotangent() const;

 private:
  struct Polygon {
    Eigen::Vector3d normal_w = Eigen::Vector3d::UnitZ();
    double offset = 0.0;
    std::vector<Eigen::Vector3i> triangles;                  // vertex indices
    std::vector<std::pair<int, int>> boundary;               // vertex indices
  };
  std::vector<Eigen::Vector3d> vertices_;
  std::vector<Polygon> polygons_;
  double largest_cotangent_ = 0.0;
};

// The default edge margin of the interior rule for point noise sigma_m
// (docs/adjustment.md "Correspondences"):
//   margin = k sigma (1 + max |cot theta|)
// A point of a face B that adjoins face A at angle theta (between the
// normals), e from the common edge, lies e sin theta from A's plane and
// projects e |cos theta| from the edge; A's k-sigma selection can keep it
// only while e sin theta <= k sigma, i.e. when its projection lies within
// k sigma |cot theta| of the edge, to which the in-plane noise adds k sigma.
// Beyond the margin no point of another face passes as A's. For the frustum
// wedge (max |cot theta| = 1.034, the side -x against the tilted plane) at
// 0.5 mm and k = 3: 3.05 mm.
double DefaultEdgeMargin(const FacePolygons& polygons, double sigma_m, double sigma_factor);

// The interior rule: the nearest used face within max_distance_m (as
// NearestFaceAssignment, through the shared index), kept only when the
// point's projection onto that face lies inside the face at least
// edge_margin_m from its boundary (FacePolygons::InteriorDepth); else -1. A
// point whose face is ambiguous (near an edge, where another surface is
// within a few sigma) is then not an observation. edge_margin_m = 0 is the
// plain nearest-face rule.
FaceAssignment InteriorFaceAssignment(std::shared_ptr<const SurfaceIndex> index,
                                      double max_distance_m, double edge_margin_m);

}  // namespace robocal
