// Small helpers the two adjustments share (gauss_markov.cc for images,
// gauss_helmert.cc for scans): wall-clock timing and observation labels.
#pragma once

#include <chrono>
#include <string>

namespace robocal::adjustment_internal {

using Clock = std::chrono::steady_clock;

inline double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// The observation's own label for messages, else "<kind> <index>"
// (e.g. "capture 3", "scan 7").
inline std::string ObservationLabel(const std::string& label, const char* kind, size_t index) {
  return label.empty() ? std::string(kind) + " " + std::to_string(index) : label;
}

}  // namespace robocal::adjustment_internal
