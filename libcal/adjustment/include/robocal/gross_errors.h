// Gross-error detection in the camera adjustment (docs/adjustment.md
// "Gross errors"): data snooping with normalised residuals and iterative
// rejection, started from a robust fit when the errors are large.
//
//   1. Calibrate() (the Gauss-Markov fit). Every point is tested
//      (ObservationTest in adjustment_problem.h: Baarda's test with an
//      a-priori sigma_0, Pope's with sigma_0 from the data) at the level
//      alpha / n_points (Bonferroni). No point above the critical value: that
//      result is returned unchanged.
//   2. Otherwise a robust fit from the same start (one term per point with a
//      ceres::CauchyLoss) finds the inliers: points tested at the robust
//      solution with a robust sigma (median of q_i), captures with more than
//      capture_fraction of their points above the critical value left out as
//      a unit, the other points above it left out.
//   3. Gauss-Markov fits on the inliers, each followed by the test: per round
//      the capture with the worst mean test value if it is inconsistent, else
//      the worst point of each capture (more of one capture only when far
//      above the critical value), until no point fails. The last fit gives
//      the statistics.
#pragma once

#include <string>

#include "robocal/calibration.h"

namespace robocal {

struct OutlierRejectionOptions {
  bool enabled = true;
  // Family-wise level of the test over all points of a fit; each point is
  // tested at alpha / n_points (Bonferroni).
  double alpha = 0.001;
  // > 0: a-priori sigma_0 of unit weight (px for unit weights), Baarda's
  // test; 0: unknown, Pope's test with sigma_0 from the residuals.
  double a_priori_sigma0 = 0.0;
  // A capture with more than this fraction of its points failing is left out.
  double capture_fraction = 0.5;
  // More than one point of a capture per round only above this times the
  // critical value.
  double far_above_factor = 10.0;
  // Scale of the Cauchy loss of the robust fit, in units of the stated
  // precision.
  double robust_scale = 3.0;
  int max_rounds = 200;
  // The stated precision of a point (px, unit weight) when no a-priori sigma
  // is given, and the factor above which sigma_0^ gives a warning.
  double stated_precision_px = 1.0;
  double sigma0_warning_factor = 3.0;

  bool IsValid(std::string* error) const;
};

// What the gross-error detection (steps 1-3 above) leaves: the last
// Gauss-Markov fit with its rejected points and captures, and the input it
// was fitted on (`input` without them; the captures keep their indices, a
// rejected capture has no points). `tested`: the robust fit and the
// rejection rounds ran (step 1 found a point above the critical value or
// sigma_0^ far above the stated precision).
struct GrossErrorScreening {
  CalibrationResult fit;
  CalibrationProblemInput inliers;
  bool tested = false;
};

// Steps 1-3 above without the notes of NoteGrossErrors. With
// rejection.enabled = false: Calibrate(input) and `input`.
StatusOr<GrossErrorScreening> ScreenGrossErrors(const CalibrationProblemInput& input,
                                                const CalibrationOptions& options,
                                                const OutlierRejectionOptions& rejection);

// The notes of a screening on the result that ends it: when `tested`, the
// numbers rejected and one line per rejected capture (result->rejected_*),
// then the warning when sigma_0^ exceeds sigma0_warning_factor x the stated
// precision.
void NoteGrossErrors(const OutlierRejectionOptions& rejection, bool tested,
                     CalibrationResult* result);

// Calibrate() with gross-error detection: ScreenGrossErrors, then
// NoteGrossErrors on its fit. The result lists the rejected points and
// captures and says so in its notes; with options.enabled = false it is
// Calibrate()'s result (plus the sigma_0 warning).
StatusOr<CalibrationResult> CalibrateWithOutlierRejection(
    const CalibrationProblemInput& input, const CalibrationOptions& options,
    const OutlierRejectionOptions& rejection);

}  // namespace robocal
