// The end every adjustment shares (gauss_markov.cc for images,
// gauss_helmert.cc for scans): what a solve reports, and the statistics of
// the result at x^ (paper eqs. 26-27; docs/adjustment.md "Statistics").
#pragma once

#include "robocal/adjustment_problem.h"
#include "robocal/calibration.h"

namespace robocal::adjustment_internal {

// Adds one solve of `problem` to `result`: iterations and timings summed
// (the Gauss-Helmert adjustment solves once per outer iteration), the
// convergence, the last step in sigma, the message and the linear solver of
// this solve.
void RecordSolve(const AdjustmentSolveSummary& summary, CalibrationResult* result);

// The statistics at x^ from the linearisation there, the same for every
// functional model:
//   n_l, n_x, r = n_l - n_x and the estimated names of `problem`;
//   sigma0^2 = v^T P v / r (eq. 26), the degeneracy check of N (an error
//     naming the undetermined combinations), C_xx = sigma0^2 N^-1 (eq. 27),
//     correlations, Gruen's T per parameter and the F thresholds;
//   the undetermined parameters, each with a "warning: ..." note;
//   a "warning: ..." note per estimate outside its physical range.
Status FinishResult(const AdjustmentProblem& problem, const Linearization& linearization,
                    const AdjustmentOptions& options, CalibrationResult* result);

}  // namespace robocal::adjustment_internal
