// SurfaceIndex: an axis-aligned bounding-box tree over a triangulated surface
// whose triangles are grouped into planar faces (a SurfaceTarget's mesh), for
// the two queries of the 3D path:
//   Closest(p_w)          the nearest surface point of a measured point, its
//                         triangle and face (correspondences, paper Section 6.4);
//   Raycast(o_w, d_w)     the first triangle a ray hits (the scan simulator).
// Eigen and std only, so that any module (adjustment, matching, simulation)
// and any plugin can use it. All coordinates are in the frame of the vertices
// (w for a target), metres. Build cost O(n log n), query cost O(log n) for
// well-spread meshes; a loop over all triangles is what the tests compare to.
//
// Usage (MakeSurfaceIndex in robocal/surface_target_index.h builds one from a
// SurfaceTarget):
//   const SurfaceIndex index = MakeSurfaceIndex(target);
//   SurfaceIndex::ClosestOptions options;
//   options.used_faces_only = true;
//   options.max_distance = 0.01;
//   if (auto hit = index.Closest(p_w, options)) { ... hit->face, hit->plane_distance ... }
#pragma once

#include <limits>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace robocal {

class SurfaceIndex {
 public:
  // A planar face: n_w . p_w = offset (|n_w| = 1, pointing out of the object).
  struct Face {
    Eigen::Vector3d normal_w = Eigen::Vector3d::UnitZ();
    double offset = 0.0;
    bool used = true;  // used for calibration (Closest can be restricted to these)
  };

  struct ClosestOptions {
    bool used_faces_only = false;
    // Points farther than this from every (allowed) triangle have no hit.
    double max_distance = std::numeric_limits<double>::infinity();
  };

  struct ClosestHit {
    int face = -1;
    int triangle = -1;
    Eigen::Vector3d closest_point = Eigen::Vector3d::Zero();  // on the triangle
    double distance = 0.0;         // |p - closest_point|, unsigned
    double plane_distance = 0.0;   // n_w . p - offset of the face's plane, signed
  };

  struct RayHit {
    double t = 0.0;  // hit point = origin + t * direction
    int triangle = -1;
    int face = -1;
  };

  // `triangle_face[k]` is the index into `faces` of triangle k. Checks (logic
  // error) that the sizes agree and every index is in range.
  SurfaceIndex(const std::vector<Eigen::Vector3d>& vertices,
               const std::vector<Eigen::Vector3i>& triangles,
               const std::vector<int>& triangle_face, const std::vector<Face>& faces);

  // The closest point of the surface to p; nullopt when no allowed triangle
  // lies within options.max_distance.
  std::optional<ClosestHit> Closest(const Eigen::Vector3d& p,
                                    const ClosestOptions& options) const;
  std::optional<ClosestHit> Closest(const Eigen::Vector3d& p) const {
    return Closest(p, ClosestOptions());
  }

  // The nearest triangle hit by origin + t * direction with t in (t_min,
  // t_max) (either side of the triangle); `direction` need not be unit
  // length (t is then in its units). nullopt when nothing is hit.
  std::optional<RayHit> Raycast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                                double t_min = 0.0,
                                double t_max = std::numeric_limits<double>::infinity()) const;

  int NumTriangles() const { return static_cast<int>(triangles_.size()); }
  const std::vector<Eigen::Vector3d>& Vertices() const { return vertices_; }
  const std::vector<Eigen::Vector3i>& Triangles() const { return triangles_; }
  const std::vector<Face>& Faces() const { return faces_; }
  int FaceOf(int triangle) const { return triangle_face_[static_cast<size_t>(triangle)]; }
  // Bounds of all vertices.
  const Eigen::Vector3d& BoxMin() const { return nodes_.front().box_min; }
  const Eigen::Vector3d& BoxMax() const { return nodes_.front().box_max; }

 private:
  struct Node {
    Eigen::Vector3d box_min, box_max;
    int left = -1, right = -1;  // children, -1 for a leaf
    int begin = 0, end = 0;     // leaf: range in order_
  };
  int Build(int begin, int end, std::vector<Eigen::Vector3d>* centroids);

  std::vector<Eigen::Vector3d> vertices_;
  std::vector<Eigen::Vector3i> triangles_;
  std::vector<int> triangle_face_;
  std::vector<Face> faces_;
  std::vector<int> order_;  // triangle ids, grouped by leaf
  std::vector<Node> nodes_;
};

// The closest point to p on the triangle (a, b, c), by the region of p
// (vertex, edge or interior) in barycentric terms.
Eigen::Vector3d ClosestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, const Eigen::Vector3d& c);

}  // namespace robocal
