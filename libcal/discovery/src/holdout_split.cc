#include "robocal/holdout_split.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>

namespace robocal {
namespace {

// Capture indices by station, each list shuffled with one generator seeded by `seed`.
std::map<int, std::vector<int>> ShuffledByStation(const std::vector<int>& station_of_capture,
                                                  std::uint64_t seed) {
  std::map<int, std::vector<int>> by_station;
  for (size_t j = 0; j < station_of_capture.size(); ++j) {
    by_station[station_of_capture[j]].push_back(static_cast<int>(j));
  }
  std::mt19937_64 rng(seed);
  for (auto& [station, captures] : by_station) std::shuffle(captures.begin(), captures.end(), rng);
  return by_station;
}

}  // namespace

bool HoldoutOptions::IsValid(std::string* error) const {
  if (!(fraction >= 0.0 && fraction < 1.0)) {
    *error = "holdout fraction must be in [0, 1), got " + std::to_string(fraction);
    return false;
  }
  if (folds < 0 || folds == 1 || folds > 100) {
    *error = "folds must be 0 (no cross-validation) or 2..100, got " + std::to_string(folds);
    return false;
  }
  return true;
}

bool HoldoutOptions::FitsCaptures(int num_captures, std::string* error) const {
  if (!IsValid(error)) return false;
  if (folds > num_captures) {
    *error = "folds: " + std::to_string(folds) + " folds for " + std::to_string(num_captures) +
             " captures, expected at most one fold per capture (2.." + std::to_string(num_captures) +
             ")";
    return false;
  }
  return true;
}

std::vector<bool> HoldoutSplit(const std::vector<int>& station_of_capture, double fraction,
                               std::uint64_t seed) {
  std::vector<bool> held_out(station_of_capture.size(), false);
  for (const auto& [station, captures] : ShuffledByStation(station_of_capture, seed)) {
    const int n = static_cast<int>(captures.size());
    int count = static_cast<int>(std::lround(fraction * n));
    if (fraction > 0.0 && n >= 2) count = std::max(count, 1);
    count = std::min(count, n - 1);
    for (int k = 0; k < count; ++k) held_out[static_cast<size_t>(captures[static_cast<size_t>(k)])] = true;
  }
  return held_out;
}

std::vector<int> AssignFolds(const std::vector<int>& station_of_capture, int folds,
                             std::uint64_t seed) {
  std::vector<int> fold(station_of_capture.size(), 0);
  if (folds < 2) return fold;
  int start = 0;
  for (const auto& [station, captures] : ShuffledByStation(station_of_capture, seed)) {
    for (size_t k = 0; k < captures.size(); ++k) {
      fold[static_cast<size_t>(captures[k])] = static_cast<int>((start + k) % folds);
    }
    start = static_cast<int>((start + captures.size()) % folds);
  }
  return fold;
}

}  // namespace robocal
