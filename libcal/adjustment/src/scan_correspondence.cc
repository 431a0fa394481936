#include "robocal/scan_correspondence.h"

#include <limits>

namespace robocal {

std::vector<WorldPlane> PlanesOfFaces(const std::vector<SurfaceFace>& faces) {
  std::vector<WorldPlane> planes;
  planes.reserve(faces.size());
  for (const SurfaceFace& face : faces) planes.push_back({face.normal_w, face.offset_m});
  return planes;
}

FaceAssignment NearestFaceAssignment(const SurfaceTarget& target, double max_distance_m) {
  struct Triangle {
    Eigen::Vector3d a, b, c;
    int face;
  };
  std::vector<Triangle> triangles;
  const std::vector<SurfaceFace>& faces = target.Faces();
  for (size_t f = 0; f < faces.size(); ++f) {
    if (!faces[f].used_for_calibration) continue;
    for (int t : faces[f].triangles) {
      const Eigen::Vector3i& index = target.Triangles()[static_cast<size_t>(t)];
      triangles.push_back({target.Vertices()[static_cast<size_t>(index(0))],
                           target.Vertices()[static_cast<size_t>(index(1))],
                           target.Vertices()[static_cast<size_t>(index(2))], static_cast<int>(f)});
    }
  }
  const double max_squared = max_distance_m * max_distance_m;
  return [triangles, max_squared](const Eigen::Vector3d& p_w) {
    double best = std::numeric_limits<double>::infinity();
    int face = -1;
    for (const Triangle& triangle : triangles) {
      const double squared =
          (ClosestPointOnTriangle(p_w, triangle.a, triangle.b, triangle.c) - p_w).squaredNorm();
      if (squared < best) {
        best = squared;
        face = triangle.face;
      }
    }
    return best <= max_squared ? face : -1;
  };
}

}  // namespace robocal
