// The order of rejection in one round of iterative data snooping
// (gross_errors.h, step 3; docs/adjustment.md "Gross errors").
//
// A gross error smears into the residuals of its neighbours: after the fit,
// good observations near a large error may fail the test too. Removing the
// observation with the largest test value T_i first and refitting lets the
// others recover (Baarda 1968; Foerstner & Wrobel 2016, Section 4.6.4.2).
// So a round rejects, from the observations with T_i > critical,
//   all_at_once (after the robust fit, whose residuals do not smear):
//       every failing observation, largest T_i first;
//   otherwise: per capture the one with the largest T_i, and besides it only
//       those with T_i > far_above_factor * critical (so far above that no
//       smearing explains them), largest first.
#pragma once

#include <cstddef>
#include <vector>

namespace robocal {

// The test value T_i of one observation and the capture it belongs to.
struct SnoopedObservation {
  int capture = 0;
  double T = 0.0;
};

// Indices into `tests` of the observations one round rejects, in the order of
// rejection (non-increasing T). Observations of captures in `skip_capture`
// (indexed by capture; shorter vectors skip nothing beyond their end) are not
// considered.
std::vector<size_t> RejectionOrder(const std::vector<SnoopedObservation>& tests, double critical,
                                   double far_above_factor, bool all_at_once,
                                   const std::vector<bool>& skip_capture = {});

}  // namespace robocal
