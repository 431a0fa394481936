// A uniform-grid spatial index over mark centres (nearest-neighbour queries
// for the identification) and small plane-to-image fits.
#pragma once

#include <optional>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "packed_key.h"

namespace robocal::circles {

class MarkIndex {
 public:
  MarkIndex(const std::vector<Eigen::Vector2d>& centres, double cell_size);

  // The nearest centre within `radius` of p (not `exclude`), or -1.
  int Nearest(const Eigen::Vector2d& p, double radius, int exclude = -1) const;
  // All centres within `radius` of p, nearest first.
  std::vector<int> Within(const Eigen::Vector2d& p, double radius) const;

 private:
  long long Key(int cx, int cy) const { return PackedKey(cx, cy); }
  const std::vector<Eigen::Vector2d>& centres_;
  double cell_;
  std::unordered_map<long long, std::vector<int>> cells_;
};

// Least-squares affine map q = A (x, y, 1): 2 x 3, or nullopt if the
// points are (nearly) collinear or fewer than 3.
std::optional<Eigen::Matrix<double, 2, 3>> FitAffine(const std::vector<Eigen::Vector2d>& from,
                                                     const std::vector<Eigen::Vector2d>& to);

// Homography q ~ H (x, y, 1) by the normalised DLT; >= 4 points, else nullopt.
std::optional<Eigen::Matrix3d> FitHomography(const std::vector<Eigen::Vector2d>& from,
                                             const std::vector<Eigen::Vector2d>& to);

Eigen::Vector2d ApplyHomography(const Eigen::Matrix3d& h, const Eigen::Vector2d& p);

}  // namespace robocal::circles
