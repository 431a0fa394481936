#include "robocal/scan_correspondence.h"

#include <memory>
#include <optional>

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

}  // namespace robocal
