// The 3D sensor's noise from the data (docs/scan-pipeline.md "Noise from the
// data"): the matcher's gates and the adjustment's edge margin scale with the
// sensor's stated per-point precision; a sensor noisier than it states
// (a structured-light sensor at 0.5 mm with the plugin's default 0.1 mm) had
// every right pose refused. The pipeline measures the noise in the scans,
//   sigma_data = median over the scans of ScanMatch::noise_sigma_m
// (each the robust scatter of a scan's points about the faces at its pose,
// scan_matching.h), and when it and the stated sigma differ by more than
// kSigmaDisagreement either way, matches every scan again with sigma_data
// and says so with both values. After the adjustment sigma0 (whose C_xx does
// not depend on the stated scale) is compared with sigma_ref the same way.
#pragma once

#include <string>
#include <vector>

#include "robocal/scan_matching.h"

namespace robocal {

// A stated and a measured sigma that differ by more than this factor
// (either way) disagree.
inline constexpr double kSigmaDisagreement = 1.5;

struct ScanNoiseEstimate {
  double stated_m = 0.0;  // the gates' point_sigma_m (the sensor's at the scans' median depth)
  double data_m = 0.0;    // sigma_data; 0 when no scan was measured
  int scans = 0;          // the scans it is the median of

  // Both known and their ratio beyond kSigmaDisagreement.
  bool Disagrees() const;
};

// sigma_data over the matched scans when at least 3 were accepted (their
// poses are right), else over every scan with a measured scatter (every
// right pose refused by gates too tight: the refined starts nearest the
// object).
ScanNoiseEstimate EstimateScanNoise(const std::vector<ScanMatch>& matches, double stated_m);

// "sensor noise: ... disagrees with ... (point_sigma_m)" with both values
// and what the gates use; "" when they agree.
std::string ScanNoiseNote(const ScanNoiseEstimate& noise);

// The adjustment's check: "" unless sigma0 and sigma_ref (m, both > 0)
// differ by more than kSigmaDisagreement; else a note with both values.
std::string Sigma0DisagreementNote(double sigma0_m, double sigma_ref_m);

}  // namespace robocal
