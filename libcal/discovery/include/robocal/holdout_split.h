// The held-out split of model-gap discovery (docs/discovery.md "Held-out
// captures"), made before any fit: by capture, stratified by station, seeded.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace robocal {

struct HoldoutOptions {
  double fraction = 0.3;   // share of each station's captures held out, [0, 1)
  std::uint64_t seed = 1;
  int folds = 0;           // > 1: k-fold cross-validation of the final comparison

  bool IsValid(std::string* error) const;
  // IsValid, and the dataset can fill the folds: folds <= num_captures
  // (a fold without a capture scores nothing).
  bool FitsCaptures(int num_captures, std::string* error) const;
  // Whether any capture is held out (fraction > 0): with none there is no
  // held-out RMS to report.
  bool HoldsOut() const { return fraction > 0.0; }
};

// Per capture (given the station of each capture): true = held out. Within
// every station the captures are shuffled with `seed` and round(fraction * n)
// of them are held out, at least one when fraction > 0 and n >= 2, and at
// least one capture of every station stays in the fit (its world-base pose
// must be estimated).
std::vector<bool> HoldoutSplit(const std::vector<int>& station_of_capture, double fraction,
                               std::uint64_t seed);

// Per capture its fold 0..folds-1, stratified by station: each station's
// shuffled captures are dealt round-robin, starting at a station-dependent
// fold so that the folds stay balanced overall.
std::vector<int> AssignFolds(const std::vector<int>& station_of_capture, int folds,
                             std::uint64_t seed);

}  // namespace robocal
