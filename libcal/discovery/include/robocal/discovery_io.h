// discovery.json (schema in docs/discovery.md "discovery.json").
#pragma once

#include <string>
#include <vector>

#include "robocal/discovery.h"
#include "robocal/holdout_split.h"
#include "robocal/status.h"

namespace robocal {

struct DiscoveryRunInfo {
  std::string dataset;                       // path as given
  HoldoutOptions holdout;
  std::vector<std::string> fit_captures;     // labels
  std::vector<std::string> holdout_captures;
  DiscoveryOptions options;
  // k-fold cross-validated RMS of the baseline and the final model (folds > 1).
  double cv_rms_baseline_px = 0.0, cv_rms_final_px = 0.0;
  // Figures written beside discovery.json (file names), and those left out with why.
  std::vector<std::string> figures;
  std::vector<std::string> figure_notes;
};

// The discovery.json text (pretty-printed JSON).
std::string DiscoveryJson(const DiscoveryReport& report, const DiscoveryRunInfo& info);

}  // namespace robocal
