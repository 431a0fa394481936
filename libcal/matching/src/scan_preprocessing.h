// The preprocessing of a matched scan (paper Section 6.5; docs/matching.md
// "Preprocessing"):
//   1. drop the points farther than max_surface_distance (10 mm) from the
//      surface of the used faces;
//   2. drop those farther than median_factor (2) times the median distance
//      of the remaining ones;
//   3. subsample to about target_count (500) points spread over the faces:
//      one point per cell of a voxel grid in w whose cell size is searched
//      (bisection) so that the occupied cells come closest to target_count;
//      points are taken in a seeded random order.
// Every kept point keeps the face it is nearest to.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "face_geometry.h"

namespace robocal::matching_internal {

struct PreprocessSettings {
  double max_surface_distance_m = 0.010;
  double median_factor = 2.0;
  int target_count = 500;
  unsigned seed = 1;
};

struct PreprocessResult {
  std::vector<int> kept;   // indices into the input points
  std::vector<int> faces;  // index into FaceGeometry::faces(), per kept point
  int near_surface = 0;    // after step 1
  int after_median = 0;    // after step 2
};

// `points_w` are the scan points in the object frame at the matched pose;
// `nearest` their nearest face and distance.
PreprocessResult PreprocessScan(const std::vector<Eigen::Vector3d>& points_w,
                                const std::vector<NearestFace>& nearest,
                                const PreprocessSettings& settings);

// Indices of about `count` of `points_w` (a subset of `candidates`), one per
// occupied cell of a voxel grid whose size is bisected for the count.
std::vector<int> SpreadSubsample(const std::vector<Eigen::Vector3d>& points_w,
                                 std::vector<int> candidates, int count, unsigned seed);

}  // namespace robocal::matching_internal
