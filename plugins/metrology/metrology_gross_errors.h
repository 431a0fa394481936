// Gross-error detection for external metrology (docs/adjustment.md "Gross
// errors"; the camera's data snooping, gross_errors.h, for a kind with a few
// observations per capture): a capture's observations are its reflector
// positions (3 rows each) or its one body pose (6 rows).
//
//   1. CalibrateMetrology. Every observation i is tested (ObservationTest,
//      adjustment_problem.h: Pope's test with sigma_0 from the data, or
//      Baarda's with an a-priori sigma_0) at alpha / n_observations
//      (Bonferroni); its critical value c_i = SnoopingCriticalValue(m_i).
//   2. While an observation has T_i > c_i: the one with the largest T_i / c_i
//      is left out -- with its whole capture when more than capture_fraction
//      of the capture's observations fail (a wrong or swapped joint reading
//      moves every reflector of the capture; a pose is one observation), else
//      alone (a reflector that was not where the tracker aimed) -- and the
//      fit repeated. One observation per round: a gross error smears into the
//      residuals of its neighbours, which recover once it is gone (Baarda
//      1968; Foerstner & Wrobel 2016, Section 4.6.4.2).
//   3. Notes: the numbers left out, one line per capture, and the sigma_0
//      warning (Sigma0Warning: sigma_0^ is unitless here, 1 = as stated).
// Pope's test (the default, a_priori_sigma0 = 0) holds when the stated
// sigma is wrong by any factor: a tracker declared ten times too precise
// gets a sigma_0 warning, not every capture rejected.
#pragma once

#include "metrology_calibration.h"
#include "robocal/gross_errors.h"

namespace robocal::metrology {

// Steps 1-3 above; with rejection.enabled = false, CalibrateMetrology plus
// the sigma_0 warning. result.rejected_points holds the reflectors left out
// alone (point_id = the reflector index, capture = index into
// input.captures), result.rejected_captures the captures left out as a unit;
// `residuals` cover every observation of input.captures at the last fit,
// those left out marked `rejected` (the RMS values are of the others).
StatusOr<MetrologyCalibration> CalibrateMetrologyScreened(const MetrologyProblemInput& input,
                                                          const AdjustmentOptions& options,
                                                          const OutlierRejectionOptions& rejection);

// calibration->residuals: every observation of `all` at the result's state,
// those it rejected (result.rejected_*, indices into `all`) marked; the RMS
// values of the others. Also for a result read back from result.json (the
// report's figure).
Status SetScreenedResiduals(const std::vector<MetrologyCapture>& all, const MetrologyConfig& sensor,
                            MetrologyCalibration* calibration);

// `captures` without what `result` rejected (its rejected_captures and
// rejected_points, indices into `captures`): the inliers that discovery and
// evaluation fit.
std::vector<MetrologyCapture> InlierCaptures(const std::vector<MetrologyCapture>& captures,
                                             const CalibrationResult& result);

}  // namespace robocal::metrology
