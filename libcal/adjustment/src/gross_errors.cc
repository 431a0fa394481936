// CalibrateWithOutlierRejection (gross_errors.h): data snooping over the
// points of the camera adjustment and iterative rejection.
#include "robocal/gross_errors.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "robocal/degeneracy.h"
#include "robocal/rejection_order.h"

namespace robocal {
namespace {

std::string Label(const CalibrationProblemInput& input, int j) {
  const std::string& label = input.captures[static_cast<size_t>(j)].label;
  return label.empty() ? "capture " + std::to_string(j) : label;
}

std::string Format(const char* format, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, value);
  return buffer;
}

// The test of one observed point at some fit.
struct PointTest {
  int capture = 0;
  int point_id = 0;
  double q = 0.0;  // v_i^T Q_vv,i^-1 v_i (whitened)
  double T = 0.0;
  double dx_px = 0.0, dy_px = 0.0;
};

struct Snooping {
  std::vector<PointTest> points;
  int redundancy = 0;
};

// The Gauss-Markov tests of every point of `input` at `state`
// (AdjustmentProblem::ObservationTests; a_priori_sigma0 = 0: Pope's test).
StatusOr<Snooping> Snoop(const CalibrationProblemInput& input, const SystemState& state,
                         const CalibrationOptions& options, double a_priori_sigma0) {
  SystemState copy = state;
  AdjustmentProblem problem(&copy);
  ROBOCAL_RETURN_IF_ERROR(problem.SetEstimated(input.estimated));
  std::vector<std::string> notes;
  ROBOCAL_RETURN_IF_ERROR(AddReprojectionTerms(input, &problem, &notes));
  ROBOCAL_RETURN_IF_ERROR(problem.Finalize());
  const Linearization linearization = problem.Linearize(options.num_threads, false);
  const NormalMatrixAnalysis analysis = AnalyseNormalMatrix(
      linearization.N, problem.EstimatedNames(), options.degeneracy_threshold);
  if (!analysis.undetermined.empty()) return DegeneracyError(analysis, options.degeneracy_threshold);
  const std::vector<std::vector<ObservationTest>> tests =
      problem.ObservationTests(analysis.inverse, a_priori_sigma0, options.num_threads);
  Snooping snooping;
  snooping.redundancy = problem.Redundancy();
  for (size_t t = 0; t < problem.Terms().size(); ++t) {
    const ResidualTerm& term = problem.Terms()[t];
    const Eigen::VectorXd& v = linearization.residuals[t];
    for (int i = 0; i < term.NumObservations(); ++i) {
      const size_t k = static_cast<size_t>(i);
      PointTest point;
      point.capture = term.capture;
      point.point_id = term.observation_ids[k];
      point.q = tests[t][k].q;
      point.T = tests[t][k].T;
      point.dx_px = v(2 * i) / term.sqrt_weights[k];
      point.dy_px = v(2 * i + 1) / term.sqrt_weights[k];
      snooping.points.push_back(point);
    }
  }
  return snooping;
}

// The robust fit from input.start: one term per point with a Cauchy loss.
StatusOr<SystemState> RobustFit(const CalibrationProblemInput& input,
                                const CalibrationOptions& options, double scale) {
  CalibrationProblemInput split;
  split.start = input.start;
  split.estimated = input.estimated;
  split.control_points = input.control_points;
  split.sensor = input.sensor;
  for (const CaptureObservations& capture : input.captures) {
    for (size_t k = 0; k < capture.points.size(); ++k) {
      CaptureObservations one = capture;
      one.points = {capture.points[k]};
      one.weights = capture.weights.empty() ? std::vector<double>{} : std::vector<double>{
                                                                          capture.weights[k]};
      split.captures.push_back(std::move(one));
    }
  }
  SystemState state = input.start;
  if (state.offsets.empty()) {
    state.offsets.assign(static_cast<size_t>(kParametersPerJoint * state.robot.NumJoints()), 0.0);
  }
  AdjustmentProblem problem(&state);
  ROBOCAL_RETURN_IF_ERROR(problem.SetEstimated(split.estimated));
  std::vector<std::string> notes;
  ROBOCAL_RETURN_IF_ERROR(AddReprojectionTerms(split, &problem, &notes, scale));
  ROBOCAL_RETURN_IF_ERROR(problem.Finalize());
  const StatusOr<AdjustmentSolveSummary> summary = problem.Solve(options);
  if (!summary.ok()) return summary.status();
  if (!summary->usable) return Status::Error("the robust fit failed: " + summary->message);
  return state;
}

// Removes point `point_id` (its first occurrence) from capture j.
void RemovePoint(CaptureObservations* capture, int point_id) {
  for (size_t k = 0; k < capture->points.size(); ++k) {
    if (capture->points[k].id != point_id) continue;
    capture->points.erase(capture->points.begin() + static_cast<std::ptrdiff_t>(k));
    if (!capture->weights.empty()) {
      capture->weights.erase(capture->weights.begin() + static_cast<std::ptrdiff_t>(k));
    }
    return;
  }
}

class Rejector {
 public:
  Rejector(const CalibrationProblemInput& input, const OutlierRejectionOptions& rejection)
      : input_(input), work_(input), rejection_(rejection),
        rejected_count_(input.captures.size(), 0) {}

  CalibrationProblemInput& Work() { return work_; }
  const std::vector<RejectedPoint>& Points() const { return points_; }
  const std::vector<RejectedCapture>& Captures() const { return captures_; }

  // Rejects what fails at `critical`. all_at_once: every failing point and
  // every inconsistent capture (after the robust fit); else one capture, or
  // the worst point per capture. Returns whether anything was rejected.
  bool Reject(const std::vector<PointTest>& tests, double critical, bool all_at_once) {
    std::map<int, int> failing;
    std::map<int, double> T_sum;
    std::map<int, int> tested;
    for (const PointTest& test : tests) {
      ++tested[test.capture];
      T_sum[test.capture] += test.T;
      if (test.T > critical) ++failing[test.capture];
    }
    // Inconsistent captures.
    std::vector<std::pair<double, int>> inconsistent;  // (mean T, capture)
    for (const auto& [j, count] : failing) {
      const size_t jj = static_cast<size_t>(j);
      const double total = static_cast<double>(input_.captures[jj].points.size());
      if (count + rejected_count_[jj] > rejection_.capture_fraction * total) {
        inconsistent.emplace_back(T_sum[j] / tested[j], j);
      }
    }
    std::sort(inconsistent.rbegin(), inconsistent.rend());
    if (!all_at_once && inconsistent.size() > 1) inconsistent.resize(1);
    std::map<int, bool> capture_gone;
    for (const auto& [mean_T, j] : inconsistent) {
      const size_t jj = static_cast<size_t>(j);
      RejectedCapture capture;
      capture.capture = j;
      capture.label = Label(input_, j);
      capture.reason = std::to_string(failing[j] + rejected_count_[jj]) + " of " +
                       std::to_string(input_.captures[jj].points.size()) +
                       " points fail the gross-error test (mean T = " + Format("%.3g", mean_T) +
                       ", critical " + Format("%.3g", critical) + ")";
      captures_.push_back(capture);
      work_.captures[jj].points.clear();
      work_.captures[jj].weights.clear();
      capture_gone[j] = true;
    }
    if (!inconsistent.empty() && !all_at_once) return true;

    std::vector<SnoopedObservation> snooped;
    snooped.reserve(tests.size());
    for (const PointTest& test : tests) snooped.push_back({test.capture, test.T});
    std::vector<bool> skip(input_.captures.size(), false);
    for (const auto& [j, gone] : capture_gone) skip[static_cast<size_t>(j)] = gone;
    bool any = !inconsistent.empty();
    for (const size_t i : RejectionOrder(snooped, critical, rejection_.far_above_factor,
                                         all_at_once, skip)) {
      const PointTest* test = &tests[i];
      RejectedPoint point;
      point.capture = test->capture;
      point.capture_label = Label(input_, test->capture);
      point.point_id = test->point_id;
      point.T = test->T;
      point.critical = critical;
      point.dx_px = test->dx_px;
      point.dy_px = test->dy_px;
      points_.push_back(point);
      ++rejected_count_[static_cast<size_t>(test->capture)];
      RemovePoint(&work_.captures[static_cast<size_t>(test->capture)], test->point_id);
      any = true;
    }
    return any;
  }

 private:
  const CalibrationProblemInput& input_;
  CalibrationProblemInput work_;
  OutlierRejectionOptions rejection_;
  std::vector<int> rejected_count_;
  std::vector<RejectedPoint> points_;
  std::vector<RejectedCapture> captures_;
};

// The critical value for `num_points` tests at family-wise level alpha.
double Critical(const OutlierRejectionOptions& rejection, size_t num_points, int redundancy,
                bool a_priori) {
  const double alpha = rejection.alpha / static_cast<double>(std::max<size_t>(num_points, 1));
  return SnoopingCriticalValue(alpha, 2, redundancy, a_priori);
}

bool AnyAbove(const std::vector<PointTest>& tests, double critical) {
  return std::any_of(tests.begin(), tests.end(),
                     [critical](const PointTest& test) { return test.T > critical; });
}

void WarnAboutSigma0(const OutlierRejectionOptions& rejection, CalibrationResult* result) {
  const double stated = rejection.a_priori_sigma0 > 0.0 ? rejection.a_priori_sigma0
                                                        : rejection.stated_precision_px;
  if (result->sigma0 > rejection.sigma0_warning_factor * stated) {
    result->notes.push_back("warning: sigma0 = " + Format("%.3g", result->sigma0) +
                            " px exceeds " + Format("%g", rejection.sigma0_warning_factor) +
                            " x the stated point precision " + Format("%g", stated) +
                            " px: gross errors or a model error remain");
  }
}

}  // namespace

bool OutlierRejectionOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  if (!(alpha > 0.0 && alpha < 1.0)) return fail("outlier alpha must be in (0, 1)");
  if (!(a_priori_sigma0 >= 0.0)) return fail("a_priori_sigma0 must be >= 0");
  if (!(capture_fraction > 0.0 && capture_fraction <= 1.0)) {
    return fail("capture_fraction must be in (0, 1]");
  }
  if (!(far_above_factor >= 1.0)) return fail("far_above_factor must be >= 1");
  if (!(robust_scale > 0.0)) return fail("robust_scale must be > 0");
  if (max_rounds < 1) return fail("max_rounds must be >= 1");
  if (!(stated_precision_px > 0.0) || !(sigma0_warning_factor > 0.0)) {
    return fail("stated_precision_px and sigma0_warning_factor must be > 0");
  }
  return true;
}

StatusOr<GrossErrorScreening> ScreenGrossErrors(const CalibrationProblemInput& input,
                                                const CalibrationOptions& options,
                                                const OutlierRejectionOptions& rejection) {
  std::string option_error;
  if (!rejection.IsValid(&option_error)) return Status::Error("calibration: " + option_error);
  StatusOr<CalibrationResult> first = Calibrate(input, options);
  const auto unscreened = [&input](CalibrationResult fit) {
    return GrossErrorScreening{std::move(fit), input, false};
  };
  if (!rejection.enabled) {
    if (!first.ok()) return first.status();
    return unscreened(std::move(first).value());
  }
  const bool a_priori = rejection.a_priori_sigma0 > 0.0;
  if (first.ok()) {
    const StatusOr<Snooping> snooping =
        Snoop(input, first->state, options, rejection.a_priori_sigma0);
    if (!snooping.ok()) return unscreened(std::move(first).value());
    const double critical =
        Critical(rejection, snooping->points.size(), snooping->redundancy, a_priori);
    // Many gross errors inflate sigma0^ and hide each other from Pope's
    // test; sigma0^ far above the stated precision starts the robust fit too.
    const double stated_sigma = a_priori ? rejection.a_priori_sigma0 : rejection.stated_precision_px;
    if (!AnyAbove(snooping->points, critical) &&
        first->sigma0 <= rejection.sigma0_warning_factor * stated_sigma) {
      return unscreened(std::move(first).value());
    }
  }

  Rejector rejector(input, rejection);
  const double stated = a_priori ? rejection.a_priori_sigma0 : rejection.stated_precision_px;
  SystemState state = first.ok() ? first->state : input.start;
  const StatusOr<SystemState> robust = RobustFit(input, options, rejection.robust_scale * stated);
  if (robust.ok()) {
    // Robust sigma: q_i ~ sigma^2 chi^2(2) for the inliers, median 2 ln 2.
    const StatusOr<Snooping> snooping = Snoop(input, *robust, options, 1.0);
    if (snooping.ok() && !snooping->points.empty()) {
      std::vector<double> q;
      for (const PointTest& point : snooping->points) q.push_back(point.q);
      std::nth_element(q.begin(), q.begin() + static_cast<std::ptrdiff_t>(q.size() / 2), q.end());
      const double sigma = std::sqrt(q[q.size() / 2] / (2.0 * std::log(2.0)));
      if (sigma > 0.0) {
        std::vector<PointTest> tests = snooping->points;
        for (PointTest& test : tests) test.T = test.q / (sigma * sigma);
        const double critical = Critical(rejection, tests.size(), snooping->redundancy, true);
        rejector.Reject(tests, critical, true);
        state = *robust;
      }
    }
  } else if (!first.ok()) {
    return first.status();
  }

  StatusOr<CalibrationResult> result = Status::Error("not run");
  for (int round = 0; round < rejection.max_rounds; ++round) {
    rejector.Work().start = state;
    result = Calibrate(rejector.Work(), options);
    if (!result.ok()) {
      return result.status().WithPrefix("after rejecting " +
                                        std::to_string(rejector.Points().size()) +
                                        " point(s) and " +
                                        std::to_string(rejector.Captures().size()) +
                                        " capture(s) as gross errors: ");
    }
    state = result->state;
    const StatusOr<Snooping> snooping =
        Snoop(rejector.Work(), state, options, rejection.a_priori_sigma0);
    if (!snooping.ok()) break;
    const double critical =
        Critical(rejection, snooping->points.size(), snooping->redundancy, a_priori);
    if (!AnyAbove(snooping->points, critical)) break;
    if (!rejector.Reject(snooping->points, critical, false)) break;
    if (round + 1 == rejection.max_rounds) {
      result->notes.push_back("warning: gross-error rejection stopped after " +
                              std::to_string(rejection.max_rounds) + " rounds");
    }
  }
  result->rejected_points = rejector.Points();
  result->rejected_captures = rejector.Captures();
  return GrossErrorScreening{std::move(result).value(), rejector.Work(), true};
}

void NoteGrossErrors(const OutlierRejectionOptions& rejection, bool tested,
                     CalibrationResult* result) {
  if (tested) {
    const bool a_priori = rejection.a_priori_sigma0 > 0.0;
    result->notes.push_back("gross errors: " + std::to_string(result->rejected_points.size()) +
                            " point(s) and " + std::to_string(result->rejected_captures.size()) +
                            " capture(s) rejected (alpha = " + Format("%g", rejection.alpha) +
                            ", " + (a_priori ? "Baarda" : "Pope") + " test)");
    for (const RejectedCapture& capture : result->rejected_captures) {
      result->notes.push_back("rejected capture " + capture.label + ": " + capture.reason);
    }
  }
  WarnAboutSigma0(rejection, result);
}

StatusOr<CalibrationResult> CalibrateWithOutlierRejection(
    const CalibrationProblemInput& input, const CalibrationOptions& options,
    const OutlierRejectionOptions& rejection) {
  StatusOr<GrossErrorScreening> screening = ScreenGrossErrors(input, options, rejection);
  if (!screening.ok()) return screening.status();
  NoteGrossErrors(rejection, screening->tested, &screening->fit);
  return std::move(screening->fit);
}

}  // namespace robocal
