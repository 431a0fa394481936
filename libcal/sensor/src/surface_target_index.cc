#include "robocal/surface_target_index.h"

#include <vector>

namespace robocal {

SurfaceIndex MakeSurfaceIndex(const SurfaceTarget& target) {
  const std::vector<SurfaceFace>& faces = target.Faces();
  std::vector<int> triangle_face(target.Triangles().size(), -1);
  std::vector<SurfaceIndex::Face> planes;
  planes.reserve(faces.size());
  for (size_t f = 0; f < faces.size(); ++f) {
    for (int t : faces[f].triangles) triangle_face.at(static_cast<size_t>(t)) = static_cast<int>(f);
    planes.push_back({faces[f].normal_w, faces[f].offset_m, faces[f].used_for_calibration});
  }
  return SurfaceIndex(target.Vertices(), target.Triangles(), triangle_face, planes);
}

}  // namespace robocal
