#include "scan_preprocessing.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <unordered_set>

#include "point_to_plane_icp.h"

namespace robocal::matching_internal {
namespace {

struct CellHash {
  size_t operator()(const Eigen::Vector3i& k) const {
    return (size_t(k.x()) * 73856093u) ^ (size_t(k.y()) * 19349663u) ^ (size_t(k.z()) * 83492791u);
  }
};
struct CellEqual {
  bool operator()(const Eigen::Vector3i& a, const Eigen::Vector3i& b) const { return a == b; }
};

// The first point (in the given order) of each occupied cell of size h.
std::vector<int> OnePerCell(const std::vector<Eigen::Vector3d>& points_w,
                            const std::vector<int>& order, double h) {
  std::unordered_set<Eigen::Vector3i, CellHash, CellEqual> cells;
  cells.reserve(order.size());
  std::vector<int> picked;
  for (const int i : order) {
    const Eigen::Vector3i key = (points_w[i] / h).array().floor().cast<int>();
    if (cells.insert(key).second) picked.push_back(i);
  }
  return picked;
}

}  // namespace

std::vector<int> SpreadSubsample(const std::vector<Eigen::Vector3d>& points_w,
                                 std::vector<int> candidates, int count, unsigned seed) {
  if (count <= 0 || static_cast<int>(candidates.size()) <= count) return candidates;
  std::mt19937 random(seed);
  std::shuffle(candidates.begin(), candidates.end(), random);
  // Enough candidates to fill the cells evenly, few enough to stay fast.
  const size_t pool = std::min(candidates.size(), size_t(40) * size_t(count));
  candidates.resize(pool);
  Eigen::Vector3d low = points_w[candidates[0]], high = low;
  for (const int i : candidates) {
    low = low.cwiseMin(points_w[i]);
    high = high.cwiseMax(points_w[i]);
  }
  // Bisection on the cell size: small cells keep (nearly) all, a cell as
  // large as the extent keeps one or a few.
  double small = 1e-6, large = std::max((high - low).norm(), 1e-6);
  std::vector<int> best = OnePerCell(points_w, candidates, large);
  for (int step = 0; step < 30; ++step) {
    const double h = std::sqrt(small * large);
    std::vector<int> picked = OnePerCell(points_w, candidates, h);
    const int n = static_cast<int>(picked.size());
    if (std::abs(n - count) < std::abs(static_cast<int>(best.size()) - count)) best = picked;
    if (n == count) break;
    (n > count ? small : large) = h;
  }
  // More than asked for: drop the surplus at random (the order is random).
  if (static_cast<int>(best.size()) > count) best.resize(count);
  return best;
}

PreprocessResult PreprocessScan(const std::vector<Eigen::Vector3d>& points_w,
                                const std::vector<NearestFace>& nearest,
                                const PreprocessSettings& settings) {
  PreprocessResult result;
  std::vector<int> near;
  std::vector<double> distances;
  for (size_t i = 0; i < points_w.size(); ++i) {
    if (nearest[i].face >= 0 && nearest[i].distance_m <= settings.max_surface_distance_m) {
      near.push_back(static_cast<int>(i));
      distances.push_back(nearest[i].distance_m);
    }
  }
  result.near_surface = static_cast<int>(near.size());
  const double limit = settings.median_factor * Median(&distances);
  std::vector<int> close;
  for (const int i : near) {
    if (nearest[i].distance_m <= limit) close.push_back(i);
  }
  result.after_median = static_cast<int>(close.size());
  result.kept = SpreadSubsample(points_w, close, settings.target_count, settings.seed);
  std::sort(result.kept.begin(), result.kept.end());
  for (const int i : result.kept) result.faces.push_back(nearest[i].face);
  return result;
}

}  // namespace robocal::matching_internal
