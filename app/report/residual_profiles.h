// Binned residual profiles for the report figures (no VTK here, so they are
// unit tested on their own): the mean of a residual component over bins of
// one explanatory variable x, with the standard deviation of the residuals
// in the bin as a band. A profile that leaves zero by more than its band /
// sqrt(points) is a systematic effect the model does not explain.
//
//   mean_k = (1 / n_k) sum_{x_j in bin k} y_j
//   std_k  = sqrt((1 / (n_k - 1)) sum (y_j - mean_k)^2)
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "report_input.h"

namespace robocal::report {

struct ProfileBin {
  double x_centre = 0.0;
  double mean = 0.0;
  double std = 0.0;  // of the residuals in the bin (0 for one point)
  int points = 0;
};

// Equal-width bins over [min x, max x]; bins with fewer than `min_points`
// samples are left out. Empty when xs is empty or all x are equal.
std::vector<ProfileBin> BinProfile(const std::vector<double>& xs, const std::vector<double>& ys,
                                   int bins, int min_points);

// The residual components against the reading of joint `joint` (0-based) of
// the capture they belong to, x in degrees for revolute joints (mm for
// prismatic ones). Residuals of captures without joints are left out.
struct JointProfile {
  int joint = 0;
  std::string x_unit;  // "deg" or "mm"
  std::vector<ProfileBin> dx;
  std::vector<ProfileBin> dy;
};
std::vector<JointProfile> JointResidualProfiles(const ReportInput& input, int bins);

// Radial profile about the image centre c = ((W - 1) / 2, (H - 1) / 2):
//   r = |p - c|, v_radial = v . (p - c) / r, v_tangential = v x (p - c) / r.
// A radial-distortion error shows as a smooth non-zero v_radial(r).
struct RadialProfile {
  std::vector<ProfileBin> radial;
  std::vector<ProfileBin> tangential;
};
RadialProfile RadialResidualProfile(const ReportInput& input, int bins);

}  // namespace robocal::report
