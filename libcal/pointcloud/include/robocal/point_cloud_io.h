// Point clouds of 3D sensors in files (docs/dataset-format.md "Point
// clouds"): PLY (ASCII and binary) and PCD (ASCII, binary, binary
// compressed), read through PCL's pcl::io; written as binary little-endian
// PLY. Coordinates in the file are taken to be metres; telling millimetres
// from metres is the matching step's job (it knows the object's size), with
// BoundingBoxExtent() below.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "robocal/status.h"

namespace robocal {

// What ReadPointCloud found besides the points.
struct PointCloudReadInfo {
  std::size_t points_in_file = 0;  // as declared by the file (width x height)
  std::size_t invalid_dropped = 0; // NaN or infinite coordinates (organised clouds' holes)
};

// Reads the x, y, z fields of a .ply or .pcd file (by extension, case
// insensitive), drops invalid points and counts them in *info (may be null).
// Every failure is one line naming the file: "<path>: cannot open: ...",
// "<path>: empty file", "<path>: not a PLY/PCD point cloud (...)",
// "<path>: no x, y, z fields", "<path>: truncated (...)",
// "<path>: no valid points (N NaN/infinite)". PCL's own console output is
// silenced while reading.
StatusOr<std::vector<Eigen::Vector3d>> ReadPointCloud(const std::string& path,
                                                      PointCloudReadInfo* info = nullptr);

// Writes points as binary little-endian PLY (float64 x, y, z), atomically
// (WriteFileAtomically): a failure leaves `path` untouched.
Status WritePointCloudPly(const std::string& path, const std::vector<Eigen::Vector3d>& points);

// max - min of the points per axis (zero for an empty cloud), the size the
// matching compares with the object's to detect a cloud in millimetres.
Eigen::Vector3d BoundingBoxExtent(const std::vector<Eigen::Vector3d>& points);

}  // namespace robocal
