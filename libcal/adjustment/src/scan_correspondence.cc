#include "robocal/scan_correspondence.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <limits>
#include <optional>
#include <utility>

#include "robocal/surface_target_index.h"

namespace robocal {

std::vector<WorldPlane> PlanesOfFaces(const std::vector<SurfaceFace>& faces) {
  std::vector<WorldPlane> planes;
  planes.reserve(faces.size());
  for (const SurfaceFace& face : faces) planes.push_back({face.normal_w, face.offset_m});
  return planes;
}

FaceAssignment NearestFaceAssignment(const SurfaceTarget& target, double max_distance_m) {
  // Face ids of the index are indices into target.Faces() (MakeSurfaceIndex).
  auto index = std::make_shared<const SurfaceIndex>(MakeSurfaceIndex(target));
  SurfaceIndex::ClosestOptions options;
  options.used_faces_only = true;
  options.max_distance = max_distance_m;
  return [index, options](const Eigen::Vector3d& p_w) {
    const std::optional<SurfaceIndex::ClosestHit> hit = index->Closest(p_w, options);
    return hit ? hit->face : -1;
  };
}

namespace {

// Distance from q to the segment (a, b).
double SegmentDistance(const Eigen::Vector3d& q, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double length_squared = ab.squaredNorm();
  const double t = length_squared > 0.0 ? std::clamp((q - a).dot(ab) / length_squared, 0.0, 1.0) : 0.0;
  return (q - (a + t * ab)).norm();
}

// q (in the triangle's plane) inside the triangle (a, b, c), edges included
// to a relative 1e-12.
bool InsideTriangle(const Eigen::Vector3d& q, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                    const Eigen::Vector3d& c, const Eigen::Vector3d& normal) {
  const double tolerance = -1e-12 * (b - a).cross(c - a).norm();
  return normal.dot((b - a).cross(q - a)) >= tolerance &&
         normal.dot((c - b).cross(q - b)) >= tolerance &&
         normal.dot((a - c).cross(q - c)) >= tolerance;
}

std::pair<int, int> EdgeKey(int a, int b) { return a < b ? std::make_pair(a, b) : std::make_pair(b, a); }

}  // namespace

FacePolygons::FacePolygons(const SurfaceIndex& index) : vertices_(index.Vertices()) {
  polygons_.resize(index.Faces().size());
  for (size_t f = 0; f < index.Faces().size(); ++f) {
    polygons_[f].normal_w = index.Faces()[f].normal_w;
    polygons_[f].offset = index.Faces()[f].offset;
  }
  // Per edge: how often each face uses it.
  std::map<std::pair<int, int>, std::map<int, int>> edge_faces;
  for (int t = 0; t < index.NumTriangles(); ++t) {
    const Eigen::Vector3i& triangle = index.Triangles()[static_cast<size_t>(t)];
    const int face = index.FaceOf(t);
    polygons_[static_cast<size_t>(face)].triangles.push_back(triangle);
    for (int k = 0; k < 3; ++k) ++edge_faces[EdgeKey(triangle[k], triangle[(k + 1) % 3])][face];
  }
  for (const auto& [edge, faces] : edge_faces) {
    for (const auto& [face, count] : faces) {
      if (count == 1) polygons_[static_cast<size_t>(face)].boundary.push_back(edge);
    }
    for (auto a = faces.begin(); a != faces.end(); ++a) {
      for (auto b = std::next(a); b != faces.end(); ++b) {
        const Eigen::Vector3d& n_a = polygons_[static_cast<size_t>(a->first)].normal_w;
        const Eigen::Vector3d& n_b = polygons_[static_cast<size_t>(b->first)].normal_w;
        const double sine = std::max(n_a.cross(n_b).norm(), 0.1);
        largest_cotangent_ = std::max(largest_cotangent_, std::abs(n_a.dot(n_b)) / sine);
      }
    }
  }
}

double FacePolygons::InteriorDepth(int face, const Eigen::Vector3d& p_w) const {
  const Polygon& polygon = polygons_[static_cast<size_t>(face)];
  const Eigen::Vector3d q = p_w - (polygon.normal_w.dot(p_w) - polygon.offset) * polygon.normal_w;
  double distance = std::numeric_limits<double>::infinity();
  for (const auto& [a, b] : polygon.boundary) {
    distance = std::min(distance, SegmentDistance(q, vertices_[static_cast<size_t>(a)],
                                                  vertices_[static_cast<size_t>(b)]));
  }
  const bool inside = std::any_of(
      polygon.triangles.begin(), polygon.triangles.end(), [&](const Eigen::Vector3i& t) {
        return InsideTriangle(q, vertices_[static_cast<size_t>(t[0])], vertices_[static_cast<size_t>(t[1])],
                              vertices_[static_cast<size_t>(t[2])], polygon.normal_w);
      });
  return inside ? distance : -distance;
}

double FacePolygons::LargestEdgeCotangent() const { return largest_cotangent_; }

double DefaultEdgeMargin(const FacePolygons& polygons, double sigma_m, double sigma_factor) {
  return sigma_factor * sigma_m * (1.0 + polygons.LargestEdgeCotangent());
}

FaceAssignment InteriorFaceAssignment(std::shared_ptr<const SurfaceIndex> index,
                                      double max_distance_m, double edge_margin_m) {
  SurfaceIndex::ClosestOptions options;
  options.used_faces_only = true;
  options.max_distance = max_distance_m;
  auto polygons = std::make_shared<const FacePolygons>(*index);
  return [index = std::move(index), polygons, options, edge_margin_m](const Eigen::Vector3d& p_w) {
    const std::optional<SurfaceIndex::ClosestHit> hit = index->Closest(p_w, options);
    if (!hit) return -1;
    if (edge_margin_m > 0.0 && polygons->InteriorDepth(hit->face, p_w) < edge_margin_m) return -1;
    return hit->face;
  };
}

}  // namespace robocal
