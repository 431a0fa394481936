// Robust estimates of a noise scale from residuals that are mostly normal
// with a few gross errors: the scan pipeline's point selection
// (scan_point_selection.h) and the matcher's estimate of the sensor's noise
// from the data (scan_matching.h, ScanMatch::noise_sigma_m).
#pragma once

#include <vector>

namespace robocal {

// 1 / Phi^-1(3/4): the median |x| of a standard normal sample is 0.6745.
inline constexpr double kMadToSigma = 1.482602218505602;

// median_k |values_k| (the mean of the two middle values for an even count);
// 0 when empty.
double MedianOfAbsolute(std::vector<double> values);

// s = 1.4826 median_k |values_k|: a consistent estimate of sigma for normal
// values about 0 with a few outliers (MAD about zero); 0 when empty.
double RobustScale(std::vector<double> values);

// The same on the values within a window that follows the estimate:
//   s_0     = RobustScale(all values)
//   s_(i+1) = RobustScale({v : |v| <= window_sigmas s_i})
// until s no longer changes (at most 20 times). Gross errors far out (points
// of other surfaces within a search band, flying pixels) then shift the
// median only while they are inside the window; a normal sample loses
// 2 (1 - Phi(window_sigmas)) of its values there (5.7e-7 at 5): unbiased.
// 0 when empty.
double WindowedRobustScale(std::vector<double> values, double window_sigmas = 5.0);

}  // namespace robocal
