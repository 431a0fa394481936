// Dense samples of the used faces of a surface target: the model the global
// matching subsamples and describes (docs/matching.md "Model preparation").
#pragma once

#include <vector>

#include <Eigen/Core>

#include "face_geometry.h"

namespace robocal::matching_internal {

struct SurfaceSamples {
  std::vector<Eigen::Vector3d> points_w;
  std::vector<Eigen::Vector3d> normals_w;  // the face normal, outwards
  std::vector<int> faces;                  // index into FaceGeometry::faces()
};

// Each triangle of each used face sampled on a regular triangular grid whose
// steps along two edges are at most spacing_m:
//   p = a + (i / n) (b - a) + (j / n) (c - a),  i, j >= 0,  i + j <= n.
SurfaceSamples SampleFaces(const FaceGeometry& geometry, double spacing_m);

}  // namespace robocal::matching_internal
