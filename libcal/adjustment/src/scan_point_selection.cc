#include "robocal/scan_point_selection.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <unordered_set>

namespace robocal {
namespace {

// A grid cell of one face: (face, floor(q / h)).
struct FaceCell {
  int face;
  Eigen::Vector3i cell;
  bool operator==(const FaceCell& other) const { return face == other.face && cell == other.cell; }
};
struct FaceCellHash {
  size_t operator()(const FaceCell& key) const {
    return (static_cast<size_t>(key.cell.x()) * 73856093u) ^
           (static_cast<size_t>(key.cell.y()) * 19349663u) ^
           (static_cast<size_t>(key.cell.z()) * 83492791u) ^ (static_cast<size_t>(key.face) * 2654435761u);
  }
};

// The first point (in `order`) of each occupied cell of size h.
std::vector<int> OnePerFaceCell(const std::vector<Eigen::Vector3d>& on_face_w,
                                const std::vector<int>& faces, const std::vector<int>& order,
                                double h) {
  std::unordered_set<FaceCell, FaceCellHash> occupied;
  occupied.reserve(order.size());
  std::vector<int> picked;
  for (const int k : order) {
    const FaceCell key{faces[static_cast<size_t>(k)],
                       (on_face_w[static_cast<size_t>(k)] / h).array().floor().cast<int>()};
    if (occupied.insert(key).second) picked.push_back(k);
  }
  return picked;
}

}  // namespace

std::vector<int> SpreadOverFaces(const std::vector<Eigen::Vector3d>& on_face_w,
                                 const std::vector<int>& faces, int count, unsigned seed) {
  std::vector<int> order;
  for (size_t k = 0; k < faces.size(); ++k) {
    if (faces[k] >= 0) order.push_back(static_cast<int>(k));
  }
  if (count <= 0 || static_cast<int>(order.size()) <= count) return order;
  std::mt19937 random(seed);
  std::shuffle(order.begin(), order.end(), random);
  Eigen::Vector3d low = on_face_w[static_cast<size_t>(order.front())], high = low;
  for (const int k : order) {
    low = low.cwiseMin(on_face_w[static_cast<size_t>(k)]);
    high = high.cwiseMax(on_face_w[static_cast<size_t>(k)]);
  }
  // Bisection (geometric) on the cell size: tiny cells keep every point, a
  // cell as large as the extent one per face.
  double small = 1e-7, large = std::max((high - low).norm(), 1e-6);
  std::vector<int> best = OnePerFaceCell(on_face_w, faces, order, large);
  for (int step = 0; step < 40; ++step) {
    const double h = std::sqrt(small * large);
    std::vector<int> picked = OnePerFaceCell(on_face_w, faces, order, h);
    const int n = static_cast<int>(picked.size());
    if (std::abs(n - count) < std::abs(static_cast<int>(best.size()) - count)) best = std::move(picked);
    if (n == count) break;
    (n > count ? small : large) = h;
  }
  // More than asked for: drop the surplus (the order is random).
  if (static_cast<int>(best.size()) > count) best.resize(static_cast<size_t>(count));
  std::sort(best.begin(), best.end());
  return best;
}

bool ScanPointSelection::IsValid(std::string* error) const {
  if (!(sigma_factor > 0.0) || !std::isfinite(sigma_factor)) {
    *error = "point selection: sigma_factor must be a positive number";
    return false;
  }
  if (!(min_scale_m > 0.0) || !std::isfinite(min_scale_m)) {
    *error = "point selection: min_scale_m must be a positive number";
    return false;
  }
  return true;
}

bool ParseScanPointRule(const std::string& text, ScanPointRule* rule) {
  if (text == "paper") {
    *rule = ScanPointRule::kKeep;
  } else if (text == "gaussian") {
    *rule = ScanPointRule::kGaussian;
  } else {
    return false;
  }
  return true;
}

const char* ScanPointRuleName(ScanPointRule rule) {
  return rule == ScanPointRule::kKeep ? "paper" : "gaussian";
}

std::vector<bool> WithinMedianFactor(const std::vector<double>& distances, double factor) {
  const double limit = factor * MedianOfAbsolute(distances);
  std::vector<bool> keep(distances.size());
  for (size_t k = 0; k < distances.size(); ++k) keep[k] = std::abs(distances[k]) <= limit;
  return keep;
}

std::vector<bool> WithinSigmaFactor(const std::vector<double>& whitened,
                                    const ScanPointSelection& selection, double* scale) {
  const double s = std::max(RobustScale(whitened), selection.min_scale_m);
  if (scale != nullptr) *scale = s;
  const double limit = selection.sigma_factor * s;
  std::vector<bool> keep(whitened.size());
  for (size_t k = 0; k < whitened.size(); ++k) keep[k] = std::abs(whitened[k]) <= limit;
  return keep;
}

}  // namespace robocal
