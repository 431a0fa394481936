// The used faces of a surface target as planar polygons, and the exact
// distance of a point to them (docs/matching.md "Distances").
//
// A face is the plane n_w . p_w = offset (|n_w| = 1, outwards) and its
// triangles. The distance of p_w to a face is
//   d = sqrt(h^2 + e^2),   h = n_w . p_w - offset,
// with e the in-plane distance of the projection of p_w to the face's
// triangles (0 inside one of them). The nearest face is found by testing
// every used face, skipping those whose |h| is already larger than the best
// distance: enough for CAD calibration objects of a few dozen triangles.
// (The SurfaceIndex of libcal/geometry serves large meshes.)
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "robocal/target_model.h"

namespace robocal::matching_internal {

struct PlanarFace {
  int face_id = 0;  // index into SurfaceTarget::Faces()
  Eigen::Vector3d normal_w = Eigen::Vector3d::UnitZ();
  double offset_m = 0.0;
  std::vector<std::array<Eigen::Vector3d, 3>> triangles_w;
  // The polygon's border: the triangle edges not shared within the face.
  std::vector<std::array<Eigen::Vector3d, 2>> border_w;
  // Per border edge: true when another used face meets the face there (an
  // edge of the modelled object, e.g. the frustum's top and a side); false
  // on the open border of the model, beyond which the real object may go on
  // unmodelled (the wedge's walls below the tilted plane).
  std::vector<bool> border_shared;
  double area_m2 = 0.0;
};

struct NearestFace {
  int face = -1;           // index into FaceGeometry::faces() (not the face id)
  double distance_m = 0.0; // exact distance to the face polygon
  // The point projects into the polygon: its distance is the plane distance
  // (points beside the face, e.g. on unmodelled sides, do not).
  bool inside = false;
  // For an inside point: the in-plane distance of its projection to the
  // polygon's border.
  double border_distance_m = 0.0;
};

// The closest point of the used faces' polygons to a point p_w
// (ClosestOnFaces): in a face's interior (its projection falls inside the
// polygon) or on a border edge.
struct SurfacePoint {
  int face = -1;  // index into FaceGeometry::faces(); -1 when no face was allowed
  Eigen::Vector3d closest_w = Eigen::Vector3d::Zero();
  double distance_m = 0.0;  // |p_w - closest_w|
  bool inside = false;      // the projection falls inside the polygon
  // For a point beyond the polygon: whether the border edge it is nearest to
  // is shared with another used face (PlanarFace::border_shared).
  bool shared_edge = false;
  // For a point inside a face: the in-plane distance of its projection to the
  // face's nearest open border edge (infinite when the face has none).
  double open_border_distance_m = 0.0;
};

class FaceGeometry {
 public:
  // The faces with used_for_calibration (empty when there is none).
  explicit FaceGeometry(const SurfaceTarget& target);

  const std::vector<PlanarFace>& faces() const { return faces_; }
  double TotalArea() const;
  // Axis-aligned bounding box of the used faces in w.
  const Eigen::Vector3d& box_min_w() const { return box_min_w_; }
  const Eigen::Vector3d& box_max_w() const { return box_max_w_; }
  double Diameter() const { return (box_max_w_ - box_min_w_).norm(); }

  // Exact distance of p_w to face k; *inside (optional) tells whether p_w
  // projects into the face polygon.
  double DistanceToFace(int k, const Eigen::Vector3d& p_w, bool* inside = nullptr) const;
  NearestFace Nearest(const Eigen::Vector3d& p_w) const;
  // The closest point to p_w on the polygons of the faces k with allowed[k]
  // (every face when `allowed` is empty), faces whose |h| exceeds the best
  // distance skipped.
  SurfacePoint ClosestOnFaces(const Eigen::Vector3d& p_w, const std::vector<char>& allowed) const;

  // True when a used face, seen from origin_w (it faces the origin), crosses
  // the segment origin_w -> p_w more than tolerance_m before p_w: the object
  // at this pose would hide p_w, so a sensor at origin_w could not have
  // measured it.
  bool Hides(const Eigen::Vector3d& origin_w, const Eigen::Vector3d& p_w, double tolerance_m) const;

 private:
  std::vector<PlanarFace> faces_;
  Eigen::Vector3d box_min_w_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d box_max_w_ = Eigen::Vector3d::Zero();
};

}  // namespace robocal::matching_internal
