// Global matching without a prediction (docs/matching.md "Global matching"):
// FPFH descriptors (Rusu et al. 2009) of the voxel-subsampled scan and
// model, and pcl::SampleConsensusPrerejective (Buch et al. 2013) for the
// pose. PCL stays inside this file pair; the interface is Eigen only.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "robocal/rigid3.h"
#include "surface_sampling.h"

namespace robocal::matching_internal {

struct GlobalSettings {
  double voxel_m = 0.004;
  int min_points_per_voxel = 3;
  double normal_radius_m = 0.010;
  double feature_radius_m = 0.020;
  double table_distance_m = 0.003;
  double table_min_area_m2 = 0.0;  // remove the dominant plane only when larger
  int iterations = 20000;
  int correspondence_randomness = 3;
  double similarity_threshold = 0.9;
  double inlier_fraction = 0.3;
};

// The subsampled model with its descriptors, prepared once per target.
class GlobalModel {
 public:
  GlobalModel(const SurfaceSamples& dense, const GlobalSettings& settings);
  ~GlobalModel();
  GlobalModel(const GlobalModel&) = delete;
  GlobalModel& operator=(const GlobalModel&) = delete;
  int size() const;

  // The scan prepared for the global search (subsampled, table removed,
  // described); reused by several attempts.
  struct Scan;
  struct ScanDeleter {
    void operator()(Scan* scan) const;
  };
  using ScanPtr = std::unique_ptr<Scan, ScanDeleter>;
  ScanPtr PrepareScan(const std::vector<Eigen::Vector3d>& points_s,
                                    std::string* notes, double* voxel_seconds,
                                    double* table_seconds, double* feature_seconds) const;
  static int ScanSize(const Scan& scan);
  // The scan's voxels after the table removal (sensor frame).
  static std::vector<Eigen::Vector3d> ScanPoints(const Scan& scan);

  // One hypothesis T_w_s (false when the search found none).
  bool Align(const Scan& scan, unsigned seed, Rigid3d* T_w_s, double* fitness) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  GlobalSettings settings_;
};

}  // namespace robocal::matching_internal
