#include "metrology_gross_errors.h"

#include <algorithm>
#include <cstdio>
#include <set>
#include <utility>

#include "robocal/adjustment_problem.h"
#include "robocal/degeneracy.h"

namespace robocal::metrology {
namespace {

std::string Format(const char* format, double value) {
  char text[64];
  std::snprintf(text, sizeof(text), format, value);
  return text;
}

// The test of one observation of the current inliers.
struct TestedObservation {
  int capture = 0;   // index into the inliers
  int slot = 0;      // its place in the capture (reflector slot; 0 for a pose)
  double T = 0.0;
  double critical = 0.0;
};

// ObservationTests of every observation of `input` at `state` (a solution
// of it); empty when the normal matrix is singular there (nothing testable).
StatusOr<std::vector<TestedObservation>> TestObservations(const MetrologyProblemInput& input,
                                                          const SystemState& state,
                                                          const AdjustmentOptions& options,
                                                          const OutlierRejectionOptions& rejection) {
  SystemState copy = state;
  AdjustmentProblem problem(&copy);
  ROBOCAL_RETURN_IF_ERROR(problem.SetEstimated(input.estimated));
  ROBOCAL_RETURN_IF_ERROR(AddMetrologyTerms(input, &problem));
  ROBOCAL_RETURN_IF_ERROR(problem.Finalize());
  const Linearization linearization = problem.Linearize(options.num_threads, false);
  const NormalMatrixAnalysis analysis =
      AnalyseNormalMatrix(linearization.N, problem.EstimatedNames(), options.degeneracy_threshold);
  if (analysis.inverse.size() == 0) return std::vector<TestedObservation>{};
  const bool a_priori = rejection.a_priori_sigma0 > 0.0;
  const std::vector<std::vector<ObservationTest>> tests =
      problem.ObservationTests(analysis.inverse, rejection.a_priori_sigma0, options.num_threads);
  int num_observations = 0;
  for (const std::vector<ObservationTest>& term : tests) num_observations += static_cast<int>(term.size());
  const double alpha = rejection.alpha / std::max(1, num_observations);
  std::vector<TestedObservation> tested;
  for (size_t t = 0; t < tests.size(); ++t) {
    const int rows = problem.Terms()[t].rows_per_observation;
    // Pope's test needs r > m (sigma_0 from the others).
    if (!a_priori && problem.Redundancy() <= rows) continue;
    const double critical = SnoopingCriticalValue(alpha, rows, problem.Redundancy(), a_priori);
    for (size_t i = 0; i < tests[t].size(); ++i) {
      tested.push_back({problem.Terms()[t].capture, static_cast<int>(i), tests[t][i].T, critical});
    }
  }
  return tested;
}

int NumObservations(const MetrologyCapture& capture) {
  return capture.T_w_s ? 1 : static_cast<int>(capture.reflectors.size());
}

// A capture goes as a unit when it has one observation (a pose) or more
// than capture_fraction of its n observations fail; else the worst alone.
bool LeavesOutCapture(int n, int failing, const OutlierRejectionOptions& rejection) {
  return n == 1 || failing > rejection.capture_fraction * n;
}

// Removes the reflector in `slot` (its index into capture->reflectors).
void EraseReflector(size_t slot, MetrologyCapture* capture) {
  capture->reflectors.erase(capture->reflectors.begin() + static_cast<std::ptrdiff_t>(slot));
  capture->p_w.erase(capture->p_w.begin() + static_cast<std::ptrdiff_t>(slot));
}

void NoteScreening(const OutlierRejectionOptions& rejection, const MetrologyConfig& sensor,
                   const std::vector<std::string>& warnings, CalibrationResult* result) {
  if (rejection.enabled) {
    const bool points = sensor.kind == MetrologyKind::kTrackerPoints;
    result->notes.push_back(
        "gross errors: " +
        (points ? std::to_string(result->rejected_points.size()) + " reflector position(s) and "
                : std::string()) +
        std::to_string(result->rejected_captures.size()) + " capture(s) rejected (alpha = " +
        Format("%g", rejection.alpha) + ", " +
        (rejection.a_priori_sigma0 > 0.0 ? "Baarda" : "Pope") + " test)");
    for (const RejectedCapture& capture : result->rejected_captures) {
      result->notes.push_back("rejected capture " + capture.label + ": " + capture.reason);
    }
    for (const RejectedPoint& point : result->rejected_points) {
      result->notes.push_back("rejected reflector " + std::to_string(point.point_id) + " of " +
                              point.capture_label + ": T = " + Format("%.4g", point.T) + " > " +
                              Format("%.4g", point.critical));
    }
  }
  result->notes.insert(result->notes.end(), warnings.begin(), warnings.end());
  // The whitened rows make sigma_0 = 1 the stated precision.
  const std::string warning = Sigma0Warning(result->sigma0, 1.0, result->redundancy,
                                            rejection.sigma0_warning_alpha, "(x the stated sigma)");
  if (!warning.empty()) result->notes.push_back(warning);
}

// The captures still in the fit, each with its index into the input, and
// what has been left out.
struct Screening {
  MetrologyProblemInput inliers;
  std::vector<int> original;  // inliers.captures[k] is input.captures[original[k]]
  std::vector<RejectedCapture> rejected_captures;
  std::vector<RejectedPoint> rejected_points;

  void RejectCapture(int k, const std::string& reason) {
    rejected_captures.push_back({original[static_cast<size_t>(k)],
                                 inliers.captures[static_cast<size_t>(k)].label, reason});
    inliers.captures.erase(inliers.captures.begin() + k);
    original.erase(original.begin() + k);
  }
  void RejectReflector(int k, int slot, double T, double critical) {
    MetrologyCapture& capture = inliers.captures[static_cast<size_t>(k)];
    rejected_points.push_back({original[static_cast<size_t>(k)], capture.label,
                               capture.reflectors[static_cast<size_t>(slot)], T, critical, 0.0, 0.0});
    EraseReflector(static_cast<size_t>(slot), &capture);
  }
};

// The robust start (sigma_0^ > robust_start_factor: large or many errors
// smear into every residual of a least-squares fit and hide from Pope's
// test). A fit with a Cauchy loss per capture (scale robust_scale x the
// stated sigma) from the same start; at its solution each observation's
// q_i = |v_i|^2 (whitened) against a robust variance factor
//   s^2 = median_i q_i / median(chi^2(m))
// and the critical value s^2 chi^2(1 - alpha / n; m): captures with more
// than capture_fraction of their observations above it are left out as a
// unit, the other observations above it alone. The least-squares fits and
// tests of step 2 then decide on the rest.
Status RobustStart(const AdjustmentOptions& options, const OutlierRejectionOptions& rejection,
                   Screening* screening) {
  MetrologyProblemInput robust = screening->inliers;
  robust.robust_scale = rejection.robust_scale;
  StatusOr<MetrologyCalibration> fit = CalibrateMetrology(robust, options);
  if (!fit.ok()) return fit.status();
  StatusOr<std::vector<Eigen::VectorXd>> whitened =
      WhitenedResiduals(fit->result.state, robust.sensor, robust.captures);
  if (!whitened.ok()) return whitened.status();
  const int rows = robust.sensor.kind == MetrologyKind::kTrackerPoints ? 3 : 6;
  std::vector<std::vector<double>> q(whitened->size());
  std::vector<double> all;
  for (size_t k = 0; k < whitened->size(); ++k) {
    const Eigen::VectorXd& v = (*whitened)[k];
    for (Eigen::Index i = 0; i + rows <= v.size(); i += rows) {
      q[k].push_back(v.segment(i, rows).squaredNorm());
      all.push_back(q[k].back());
    }
  }
  if (all.empty()) return Status::Ok();
  std::nth_element(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(all.size() / 2), all.end());
  const double median = all[all.size() / 2];
  const double chi2_median = SnoopingCriticalValue(0.5, rows, 1, /*a_priori=*/true);
  const double variance = std::max(median / chi2_median, 1e-300);
  const double critical = variance * SnoopingCriticalValue(rejection.alpha / static_cast<double>(all.size()),
                                                           rows, 1, /*a_priori=*/true);
  // Back to front, so that the indices of the captures still to visit hold.
  for (int k = static_cast<int>(q.size()) - 1; k >= 0; --k) {
    const std::vector<double>& qk = q[static_cast<size_t>(k)];
    int failing = 0;
    double worst = 0.0;
    for (double value : qk) {
      failing += value > critical ? 1 : 0;
      worst = std::max(worst, value);
    }
    if (failing == 0) continue;
    const int n = static_cast<int>(qk.size());
    if (LeavesOutCapture(n, failing, rejection)) {
      screening->RejectCapture(
          k, std::to_string(failing) + " of " + std::to_string(n) +
                 " observation(s) far off at the robust fit (|v|^2 = " + Format("%.4g", worst) +
                 " > " + Format("%.4g", critical) + "): a wrong joint reading, a swapped or moved capture?");
      continue;
    }
    for (int slot = n - 1; slot >= 0; --slot) {
      if (qk[static_cast<size_t>(slot)] > critical) {
        screening->RejectReflector(k, slot, qk[static_cast<size_t>(slot)] / variance, critical / variance);
      }
    }
  }
  return Status::Ok();
}

}  // namespace

StatusOr<MetrologyCalibration> CalibrateMetrologyScreened(const MetrologyProblemInput& input,
                                                          const AdjustmentOptions& options,
                                                          const OutlierRejectionOptions& rejection) {
  std::string error;
  if (!rejection.IsValid(&error)) return Status::Error("gross-error options: " + error);
  StatusOr<MetrologyCalibration> fit = CalibrateMetrology(input, options);
  if (!fit.ok()) return fit;
  MetrologyCalibration calibration = std::move(fit).value();
  std::vector<std::string> warnings;
  Screening screening;
  screening.inliers = input;
  screening.original.resize(input.captures.size());
  for (size_t j = 0; j < input.captures.size(); ++j) screening.original[j] = static_cast<int>(j);
  if (rejection.enabled && calibration.result.sigma0 > rejection.robust_start_factor) {
    Screening robust = screening;
    const Status started = RobustStart(options, rejection, &robust);
    StatusOr<MetrologyCalibration> refit =
        started.ok() ? CalibrateMetrology(robust.inliers, options) : StatusOr<MetrologyCalibration>(started);
    if (refit.ok()) {
      calibration = std::move(refit).value();
      screening = std::move(robust);
    } else {
      warnings.push_back("warning: the robust start of the gross-error test failed (" +
                         refit.message() + "); the tests start from the least-squares fit");
    }
  }
  for (int round = 0; rejection.enabled; ++round) {
    StatusOr<std::vector<TestedObservation>> tested =
        TestObservations(screening.inliers, calibration.result.state, options, rejection);
    if (!tested.ok()) return tested.status();
    const auto worst = std::max_element(
        tested->begin(), tested->end(), [](const TestedObservation& a, const TestedObservation& b) {
          return a.T / a.critical < b.T / b.critical;
        });
    if (worst == tested->end() || !(worst->T > worst->critical)) break;
    if (round == rejection.max_rounds) {
      warnings.push_back("warning: gross-error rejection stopped after " +
                         std::to_string(rejection.max_rounds) + " rounds with observations still failing");
      break;
    }
    const int k = worst->capture;
    const MetrologyCapture& capture = screening.inliers.captures[static_cast<size_t>(k)];
    int failing = 0;
    for (const TestedObservation& t : *tested) failing += (t.capture == k && t.T > t.critical) ? 1 : 0;
    const int n = NumObservations(capture);
    const std::string label = capture.label;
    const bool whole_capture = LeavesOutCapture(n, failing, rejection);
    Screening next = screening;
    if (whole_capture) {
      next.RejectCapture(k, std::to_string(failing) + " of " + std::to_string(n) +
                                " observation(s) fail the test (T = " + Format("%.4g", worst->T) +
                                " > " + Format("%.4g", worst->critical) +
                                "): a wrong joint reading, a swapped or moved capture?");
    } else {
      next.RejectReflector(k, worst->slot, worst->T, worst->critical);
    }
    StatusOr<MetrologyCalibration> refit = CalibrateMetrology(next.inliers, options);
    if (!refit.ok()) {
      warnings.push_back("warning: gross-error rejection stopped: the fit without " +
                         std::string(whole_capture ? "" : "a reflector of ") +
                         label + " failed (" + refit.message() + "); it is kept");
      break;
    }
    calibration = std::move(refit).value();
    screening = std::move(next);
  }
  calibration.result.rejected_captures = screening.rejected_captures;
  calibration.result.rejected_points = screening.rejected_points;
  const size_t total = input.captures.size();
  if (screening.rejected_captures.size() * 3 > total) {
    warnings.push_back("warning: " + std::to_string(screening.rejected_captures.size()) + " of " +
                       std::to_string(total) +
                       " captures rejected: more than a third points to a model error (a missing "
                       "robot effect, a wrong reflector layout) rather than gross errors; try "
                       "robocal discover");
  }
  ROBOCAL_RETURN_IF_ERROR(SetScreenedResiduals(input.captures, input.sensor, &calibration));
  NoteScreening(rejection, input.sensor, warnings, &calibration.result);
  return calibration;
}

Status SetScreenedResiduals(const std::vector<MetrologyCapture>& all, const MetrologyConfig& sensor,
                            MetrologyCalibration* calibration) {
  StatusOr<std::vector<MetrologyResidual>> residuals =
      PredictResiduals(calibration->result.state, sensor, all);
  if (!residuals.ok()) return residuals.status();
  std::set<int> captures;
  std::set<std::pair<int, int>> reflectors;
  for (const RejectedCapture& c : calibration->result.rejected_captures) captures.insert(c.capture);
  for (const RejectedPoint& p : calibration->result.rejected_points) reflectors.insert({p.capture, p.point_id});
  for (MetrologyResidual& r : *residuals) {
    r.rejected = captures.count(r.capture) > 0 || reflectors.count({r.capture, r.reflector}) > 0;
  }
  calibration->residuals = std::move(residuals).value();
  RmsOf(calibration->residuals, &calibration->rms_position_m, &calibration->rms_rotation_rad);
  calibration->result.rms_distance_m = calibration->rms_position_m;
  return Status::Ok();
}

std::vector<MetrologyCapture> InlierCaptures(const std::vector<MetrologyCapture>& captures,
                                             const CalibrationResult& result) {
  std::set<int> rejected;
  for (const RejectedCapture& c : result.rejected_captures) rejected.insert(c.capture);
  std::vector<MetrologyCapture> inliers;
  for (size_t j = 0; j < captures.size(); ++j) {
    if (rejected.count(static_cast<int>(j))) continue;
    MetrologyCapture capture = captures[j];
    for (const RejectedPoint& p : result.rejected_points) {
      if (p.capture != static_cast<int>(j)) continue;
      const auto it = std::find(capture.reflectors.begin(), capture.reflectors.end(), p.point_id);
      if (it != capture.reflectors.end()) EraseReflector(static_cast<size_t>(it - capture.reflectors.begin()), &capture);
    }
    if (NumObservations(capture) > 0) inliers.push_back(std::move(capture));
  }
  return inliers;
}

}  // namespace robocal::metrology
