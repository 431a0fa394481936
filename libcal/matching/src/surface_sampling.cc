#include "surface_sampling.h"

#include <algorithm>
#include <cmath>

namespace robocal::matching_internal {

SurfaceSamples SampleFaces(const FaceGeometry& geometry, double spacing_m) {
  SurfaceSamples samples;
  for (size_t k = 0; k < geometry.faces().size(); ++k) {
    const PlanarFace& face = geometry.faces()[k];
    for (const auto& t : face.triangles_w) {
      const double longest = std::max((t[1] - t[0]).norm(), (t[2] - t[0]).norm());
      const int n = std::max(1, static_cast<int>(std::ceil(longest / spacing_m)));
      for (int i = 0; i <= n; ++i) {
        for (int j = 0; i + j <= n; ++j) {
          samples.points_w.push_back(t[0] + (double(i) / n) * (t[1] - t[0]) +
                                     (double(j) / n) * (t[2] - t[0]));
          samples.normals_w.push_back(face.normal_w);
          samples.faces.push_back(static_cast<int>(k));
        }
      }
    }
  }
  return samples;
}

}  // namespace robocal::matching_internal
