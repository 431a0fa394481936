#include "robocal/scan_correspondence.h"

#include <limits>

namespace robocal {

std::vector<WorldPlane> PlanesOfFaces(const std::vector<SurfaceFace>& faces) {
  std::vector<WorldPlane> planes;
  planes.reserve(faces.size());
  for (const SurfaceFace& face : faces) planes.push_back({face.normal_w, face.offset_m});
  return planes;
}

// Regions by the barycentric signs of the projection of p (vertex regions,
// edge regions, interior), from the dot products with the edge vectors.
Eigen::Vector3d ClosestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + (d1 / (d1 - d3)) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  }
  const double denominator = 1.0 / (va + vb + vc);
  return a + ab * (vb * denominator) + ac * (vc * denominator);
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
