// Which measured points of the scans enter the Gauss-Helmert adjustment
// (docs/scan-pipeline.md "Point selection").
//
// The paper (Section 6.5) drops, per scan, the points beyond twice the median
// point-to-surface distance. For Gaussian noise that keeps |d| < 2 * 0.674
// sigma = 1.35 sigma, about 82 % of the points, whose spread is 0.69 sigma:
// sigma0 (eq. 37) then measures the filter, not the sensor, and the reported
// C_xx is too small by the same factor. kGaussian keeps that filter for the
// first outer iteration only (robust start) and then selects, at every
// re-assignment, from all points within the preprocessing's 10 mm band those
// consistent with a normal distribution:
//   r_k = sqrt(w_k) f_k(x^, m_k)                  (whitened condition, metres)
//   s   = max(1.4826 median_k |r_k|, min_scale_m)  (robust scale: MAD)
//   keep k  <=>  |r_k| <= sigma_factor * s
// A normal distribution cut at +-k sigma keeps 2 Phi(k) - 1 of the points
// (99.73 % at k = 3) and has the spread
//   sigma sqrt(1 - 2 k phi(k) / (2 Phi(k) - 1))   (0.987 sigma at k = 3),
// so sigma0 is unbiased to 1.3 % while outliers beyond 3 s are left out.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "robocal/robust_scale.h"  // RobustScale, the scale s below

namespace robocal {

enum class ScanPointRule {
  kKeep,      // the given selection throughout (the paper's behaviour)
  kGaussian,  // re-selected at x^ by |r_k| <= sigma_factor * robust scale
};

struct ScanPointSelection {
  // kKeep by default here (the adjustment uses the points it is given); the
  // scan pipeline's default is kGaussian (scan_pipeline.h,
  // GaussianSelectionOptions; docs/scan-pipeline.md "Point selection").
  ScanPointRule rule = ScanPointRule::kKeep;
  // k of the Gaussian-consistent rule.
  double sigma_factor = 3.0;
  // Floor of the robust scale s: noise-free data (s ~ 1e-16 m) keeps the
  // points within sigma_factor * min_scale_m.
  double min_scale_m = 1e-9;

  bool IsValid(std::string* error) const;
};

// "paper" -> kKeep, "gaussian" -> kGaussian; false for anything else.
bool ParseScanPointRule(const std::string& text, ScanPointRule* rule);
const char* ScanPointRuleName(ScanPointRule rule);

// The paper's filter (Section 6.5): keep[k] = |distances_k| <= factor *
// median_k |distances_k|.
std::vector<bool> WithinMedianFactor(const std::vector<double>& distances, double factor);

// The Gaussian-consistent rule above on whitened conditions r_k; *scale
// (may be null) receives s.
std::vector<bool> WithinSigmaFactor(const std::vector<double>& whitened,
                                    const ScanPointSelection& selection, double* scale);

// About `count` of the points with a face (faces[k] >= 0), spread evenly
// over the faces: one point (in a random order drawn from `seed`) per
// occupied cell of a grid over q_k, the point projected onto its face's
// plane, the cell size bisected until about `count` cells are occupied.
// Which points are kept then does not depend on their distances from the
// face: a grid over the measured 3D points instead keeps one point per
// occupied cell, and the cells that only the tails of the noise reach are as
// many picks as the dense ones, so the kept distances are wider than the
// noise (sigma0 high). All points with a face when there are not more than
// `count`; the indices are sorted.
std::vector<int> SpreadOverFaces(const std::vector<Eigen::Vector3d>& on_face_w,
                                 const std::vector<int>& faces, int count, unsigned seed);

}  // namespace robocal
