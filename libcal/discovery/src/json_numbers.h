// JSON output helpers of discovery.json (discovery_io.cc, scan_discovery.cc).
#pragma once

#include <cmath>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "robocal/discovery.h"

namespace robocal::discovery_json {

using ojson = nlohmann::ordered_json;

// JSON has no infinity or NaN: those become null.
inline ojson Number(double value) { return std::isfinite(value) ? ojson(value) : ojson(nullptr); }

inline ojson Vector(const Eigen::VectorXd& values) {
  ojson array = ojson::array();
  for (int k = 0; k < values.size(); ++k) array.push_back(Number(values(k)));
  return array;
}

// One entry of an iteration's "candidates" list, the same for camera and
// scan datasets (docs/discovery.md "discovery.json").
ojson CandidateJson(const CandidateResult& c);

}  // namespace robocal::discovery_json
