// CalibrateWithOutlierRejection (gross_errors.h): data snooping over the
// points of the camera adjustment and iterative rejection.
#include "robocal/gross_errors.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <optional>

#include "robocal/degeneracy.h"
#include "robocal/f_distribution.h"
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

// The capture-level test of one capture at some fit (gross_errors.h).
struct CaptureTest {
  int capture = 0;
  GroupTest test;         // estimate: dx, dy [px], omega [rad], s [1]
  double rms_px = 0.0;    // RMS over the capture's points of the estimated offset
};

struct Snooping {
  std::vector<PointTest> points;
  std::vector<CaptureTest> captures;  // the captures with an identifiable extension
  int redundancy = 0;
};

constexpr int kCaptureOffsetColumns = 4;  // dx, dy, omega, s

// The columns of a capture's own image shift, rotation and scale at its
// predicted points u_k (px), whitened with sqrt(w_k): per point the rows
//   d l^ / d(dx, dy, omega, s) = [1 0 -(y_k - y_c) x_k - x_c; 0 1 x_k - x_c y_k - y_c]
// with (x_c, y_c) the weighted centroid of the u_k. Centred, the four
// columns are mutually orthogonal.
Eigen::MatrixXd CaptureOffsetColumns(const std::vector<Eigen::Vector2d>& predicted,
                                     const std::vector<double>& sqrt_weights) {
  const int n = static_cast<int>(predicted.size());
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  double weight_sum = 0.0;
  for (int k = 0; k < n; ++k) {
    const double w = sqrt_weights[static_cast<size_t>(k)] * sqrt_weights[static_cast<size_t>(k)];
    centroid += w * predicted[static_cast<size_t>(k)];
    weight_sum += w;
  }
  if (weight_sum > 0.0) centroid /= weight_sum;
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(2 * n, kCaptureOffsetColumns);
  for (int k = 0; k < n; ++k) {
    const double root_w = sqrt_weights[static_cast<size_t>(k)];
    const Eigen::Vector2d d = predicted[static_cast<size_t>(k)] - centroid;
    C.row(2 * k) << root_w, 0.0, -root_w * d.y(), root_w * d.x();
    C.row(2 * k + 1) << 0.0, root_w, root_w * d.x(), root_w * d.y();
  }
  return C;
}

// The Gauss-Markov tests of every point of `input` at `state`
// (AdjustmentProblem::Tests: ObservationTests; a_priori_sigma0 = 0: Pope's test)
// and, with capture_test, the capture-level test of every capture
// (GroupTests with CaptureOffsetColumns), in one evaluation of the terms.
StatusOr<Snooping> Snoop(const CalibrationProblemInput& input, const SystemState& state,
                         const CalibrationOptions& options, double a_priori_sigma0,
                         bool capture_test = false) {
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
  // The observed points of each term: its observations are the capture's
  // points in order, less those that did not project.
  const std::vector<ResidualTerm>& terms = problem.Terms();
  std::vector<std::vector<Eigen::Vector2d>> observed(capture_test ? terms.size() : 0);
  for (size_t t = 0; t < observed.size(); ++t) {
    const std::vector<ImagePoint>& points =
        input.captures[static_cast<size_t>(terms[t].capture)].points;
    size_t cursor = 0;
    for (const int id : terms[t].observation_ids) {
      while (cursor < points.size() && points[cursor].id != id) ++cursor;
      ROBOCAL_CHECK(cursor < points.size(), "term point " << id << " not in its capture");
      observed[t].push_back(points[cursor++].p_i);
    }
  }
  std::vector<std::vector<Eigen::Vector2d>> predicted(observed.size());
  const TermGroupColumns columns = [&](size_t t, const Eigen::VectorXd& v) {
    const ResidualTerm& term = terms[t];
    std::vector<Eigen::Vector2d>& u = predicted[t];  // one slot per term: thread-safe
    u.resize(observed[t].size());
    for (size_t k = 0; k < u.size(); ++k) {
      const int i = static_cast<int>(k);
      u[k] = observed[t][k] + Eigen::Vector2d(v(2 * i), v(2 * i + 1)) / term.sqrt_weights[k];
    }
    return CaptureOffsetColumns(u, term.sqrt_weights);
  };
  // Points and captures in one evaluation of the terms.
  const AdjustmentProblem::TermTests tests = problem.Tests(
      analysis.inverse, a_priori_sigma0, capture_test ? &columns : nullptr, options.num_threads);
  Snooping snooping;
  snooping.redundancy = problem.Redundancy();
  for (size_t t = 0; t < terms.size(); ++t) {
    const ResidualTerm& term = terms[t];
    const Eigen::VectorXd& v = linearization.residuals[t];
    for (int i = 0; i < term.NumObservations(); ++i) {
      const size_t k = static_cast<size_t>(i);
      PointTest point;
      point.capture = term.capture;
      point.point_id = term.observation_ids[k];
      point.q = tests.observations[t][k].q;
      point.T = tests.observations[t][k].T;
      point.dx_px = v(2 * i) / term.sqrt_weights[k];
      point.dy_px = v(2 * i + 1) / term.sqrt_weights[k];
      snooping.points.push_back(point);
    }
  }
  if (!capture_test) return snooping;
  const std::vector<GroupTest>& groups = tests.groups;
  for (size_t t = 0; t < terms.size(); ++t) {
    if (groups[t].q == 0) continue;
    CaptureTest capture;
    capture.capture = terms[t].capture;
    capture.test = groups[t];
    // RMS of C p^ in pixels (unit weights: the offset itself).
    const Eigen::VectorXd offset =
        CaptureOffsetColumns(predicted[t], std::vector<double>(predicted[t].size(), 1.0)) *
        groups[t].estimate;
    capture.rms_px = std::sqrt(offset.squaredNorm() / static_cast<double>(predicted[t].size()));
    snooping.captures.push_back(capture);
  }
  return snooping;
}

// The robust fit from input.start: a Cauchy loss on every point (one term per
// capture, the loss per observation: pointwise_robust_cost.h).
StatusOr<SystemState> RobustFit(const CalibrationProblemInput& input,
                                const CalibrationOptions& options, double scale) {
  SystemState state = input.start;
  if (state.offsets.empty()) {
    state.offsets.assign(static_cast<size_t>(kParametersPerJoint * state.robot.NumJoints()), 0.0);
  }
  AdjustmentProblem problem(&state);
  ROBOCAL_RETURN_IF_ERROR(problem.SetEstimated(input.estimated));
  std::vector<std::string> notes;
  ROBOCAL_RETURN_IF_ERROR(AddReprojectionTerms(input, &problem, &notes, scale));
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

  // Rejects capture j as a unit for a systematic offset (the capture-level test).
  void RejectSystematic(int j, const std::string& reason) {
    const size_t jj = static_cast<size_t>(j);
    captures_.push_back({j, Label(input_, j), reason});
    work_.captures[jj].points.clear();
    work_.captures[jj].weights.clear();
    ++systematic_;
  }
  int NumSystematic() const { return systematic_; }

 private:
  const CalibrationProblemInput& input_;
  CalibrationProblemInput work_;
  OutlierRejectionOptions rejection_;
  std::vector<int> rejected_count_;
  std::vector<RejectedPoint> points_;
  std::vector<RejectedCapture> captures_;
  int systematic_ = 0;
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

// The factor by which the captures' offsets as a whole exceed the noise:
//   k = max(1, median_j r_j),  r_j = z_j / F^-1(1/2; q_j, inf),
// z_j = T_j / q_j of capture j at the capture-level robust fit
// (RobustCaptureRanking), the median over the tested captures of each one's
// statistic against the median of its null distribution (docs/adjustment.md
// "Capture-level test"). A missing model term (a joint's elasticity, a lens
// term) moves every capture's image a little, so that with hundreds of points
// per capture most of them differ from the noise significantly; a gross error
// (swapped joint readings, a wrong pose) moves a few captures far more than
// the others, and the robust fit keeps them from bending the rest. Taken
// against k the test asks the second question, not the first. 1 for fewer
// than kMinCapturesForSpread captures, whose median a single gross error
// would move.
constexpr size_t kMinCapturesForSpread = 8;
double CaptureSpreadFactor(const std::vector<CaptureTest>& tests, const std::vector<double>& z) {
  std::vector<double> ratio;
  for (const CaptureTest& test : tests) {
    const size_t j = static_cast<size_t>(test.capture);
    if (test.test.q <= 0 || j >= z.size()) continue;
    ratio.push_back(z[j] / FDistributionQuantile(0.5, test.test.q, kInfiniteDegreesOfFreedom));
  }
  if (ratio.size() < kMinCapturesForSpread) return 1.0;
  const auto middle = ratio.begin() + static_cast<std::ptrdiff_t>(ratio.size() / 2);
  std::nth_element(ratio.begin(), middle, ratio.end());
  return std::max(1.0, *middle);
}

// The far end of the captures' own spread at the robust fit: Tukey's
// fence Q3 + 1.5 IQR on ln r_j (r_j as in CaptureSpreadFactor), returned as
// a bound on r_j; +inf for fewer than kMinCapturesForSpread tested captures.
// A model error spreads its offsets continuously over the captures, with a
// longer tail than k F(q, inf) (in a 15-capture cell with a bent joint the
// robust fit leaves z from 0.3 to 141 at a median of 8); a gross error lies
// beyond the rest (z 1700 against a median of 5 in the same cell with one
// capture shifted 3 px). With a spread k > 1 a capture is rejected only
// when significant against k F and beyond this fence.
double SpreadFence(const std::vector<CaptureTest>& tests, const std::vector<double>& z) {
  std::vector<double> log_ratio;
  for (const CaptureTest& test : tests) {
    const size_t j = static_cast<size_t>(test.capture);
    if (test.test.q <= 0 || j >= z.size() || !(z[j] > 0.0)) continue;
    log_ratio.push_back(
        std::log(z[j] / FDistributionQuantile(0.5, test.test.q, kInfiniteDegreesOfFreedom)));
  }
  if (log_ratio.size() < kMinCapturesForSpread) return std::numeric_limits<double>::infinity();
  std::sort(log_ratio.begin(), log_ratio.end());
  const size_t m = log_ratio.size();
  const double q1 = log_ratio[m / 4], q3 = log_ratio[(3 * m) / 4];
  return std::exp(q3 + 1.5 * (q3 - q1));
}

// Holm's step-down over the m tested captures (the k-th smallest p against
// alpha / (m - k)), each statistic divided by `spread` (1: the plain test),
// most significant first; offsets below min_offset_px are left out.
std::vector<const CaptureTest*> HolmSignificant(const std::vector<CaptureTest>& tests, double spread,
                                                double alpha, double min_offset_px) {
  std::vector<std::pair<double, const CaptureTest*>> order;
  for (const CaptureTest& test : tests) {
    const double p = spread > 1.0 && test.test.q > 0
                         ? FDistributionUpperTail(test.test.T / test.test.q / spread, test.test.q,
                                                  kInfiniteDegreesOfFreedom)
                         : test.test.p_value;
    order.push_back({p, &test});
  }
  std::stable_sort(order.begin(), order.end(), [](const auto& a, const auto& b) {
    return a.first < b.first || (a.first == b.first && a.second->test.p_value < b.second->test.p_value);
  });
  const size_t m = order.size();
  size_t k = 0;
  while (k < m && order[k].first * static_cast<double>(m - k) < alpha) ++k;
  std::vector<const CaptureTest*> significant;
  for (size_t i = 0; i < k; ++i) {
    // An offset far below any point's precision is no gross error (noise-free
    // data: rounding and the solve's remainder, ~1e-9 px).
    if (order[i].second->rms_px >= min_offset_px) significant.push_back(order[i].second);
  }
  return significant;
}

// The captures to reject for their offset, given the robust ranking's z_j
// (RobustCaptureRanking) of the least-squares tests: with a spread k =
// CaptureSpreadFactor > 1 those significant against k F (Holm) and beyond
// the SpreadFence, else those significant against the noise.
std::vector<const CaptureTest*> StandingOut(const std::vector<CaptureTest>& tests,
                                            const std::vector<double>& z, double alpha,
                                            double min_offset_px, double* spread) {
  *spread = CaptureSpreadFactor(tests, z);
  std::vector<const CaptureTest*> significant =
      HolmSignificant(tests, *spread, alpha, min_offset_px);
  if (*spread <= 1.0) return significant;
  const double fence = SpreadFence(tests, z);
  const auto inside = [&](const CaptureTest* test) {
    const size_t j = static_cast<size_t>(test->capture);
    return z[j] / FDistributionQuantile(0.5, test->test.q, kInfiniteDegreesOfFreedom) <= fence;
  };
  significant.erase(std::remove_if(significant.begin(), significant.end(), inside),
                    significant.end());
  return significant;
}

// ln P(F(q, dof) > T / q), also where P underflows: there the chi^2(q) tail
// ln Q(q/2, T/2) ~ (q/2 - 1) ln(T/2) - T/2 - ln Gamma(q/2) (enough to rank).
double LogUpperTail(double T, int q, double dof) {
  const double p = FDistributionUpperTail(T / q, q, dof);
  if (p > 1e-290) return std::log(p);
  const double a = 0.5 * q, x = 0.5 * T;
  return (a - 1.0) * std::log(x) - x - std::lgamma(a);
}

// Whether the capture-level hypothesis (capture `worst` offset) explains the
// data better than the point hypotheses: its Holm-adjusted ln p below the
// Bonferroni-adjusted ln p of the worst point.
bool CaptureBeforePoints(const CaptureTest& worst, size_t num_captures,
                         const Snooping& snooping, bool a_priori) {
  double T_point = 0.0;
  for (const PointTest& point : snooping.points) T_point = std::max(T_point, point.T);
  const int r = snooping.redundancy;
  const double point_dof = a_priori || r <= 2 ? kInfiniteDegreesOfFreedom : r - 2.0;
  const double capture_dof =
      a_priori || r <= worst.test.q ? kInfiniteDegreesOfFreedom : r - worst.test.q;
  const double log_point = LogUpperTail(T_point, 2, point_dof) +
                           std::log(static_cast<double>(std::max<size_t>(1, snooping.points.size())));
  const double log_capture = LogUpperTail(worst.test.T, worst.test.q, capture_dof) +
                             std::log(static_cast<double>(std::max<size_t>(1, num_captures)));
  return log_capture < log_point;
}

// "shift (dx, dy) px, rotation w mrad, scale s % (RMS r px); T = ..., p = ..."
std::string DescribeOffset(const CaptureTest& capture, size_t family, double alpha) {
  const Eigen::VectorXd& p = capture.test.estimate;
  char buffer[320];
  std::snprintf(buffer, sizeof buffer,
                "shift (%.3g, %.3g) px at the centroid of its points, rotation %.3g mrad, "
                "scale %.3g %%, RMS %.3g px; capture-level test T = %.4g (q = %d, group "
                "redundancy %.3g), p = %.3g, Holm over %zu captures at alpha = %g",
                p(0), p(1), 1e3 * p(2), 1e2 * p(3), capture.rms_px, capture.test.T,
                capture.test.q, capture.test.redundancy, capture.test.p_value, family, alpha);
  return buffer;
}

void WarnAboutSigma0(const OutlierRejectionOptions& rejection, CalibrationResult* result) {
  const double stated = rejection.a_priori_sigma0 > 0.0 ? rejection.a_priori_sigma0
                                                        : rejection.stated_precision_px;
  const std::string warning = Sigma0Warning(result->sigma0, stated, result->redundancy,
                                            rejection.sigma0_warning_alpha, "px");
  if (!warning.empty()) result->notes.push_back(warning);
}

// Several offset captures mask each other: the least-squares fit absorbs
// part of their offsets and smears the rest into clean captures, so the
// largest capture-level T need not be a bad capture (Baarda's tests assume
// one error at a time). A capture-level robust fit ranks them instead:
// iteratively reweighted least squares with one weight per capture,
//   z_j = T_j / (w_j q_j)   (T_j of the weighted fit; whitening scales it by w_j)
//   w_j = 1 / (1 + z_j / c),  c = F(1 - alpha / m; q, r - q)
// (a Cauchy weight on the capture's normalised offset, c its critical value),
// from the least-squares fit until no weight changes by more than 1 %
// (relative) or what the tests take from it (the captures standing out,
// StandingOut, the first of them and the spread within 5 %) has been that
// of the round before twice in a row, at most 10 rounds. Returns z_j at the
// robust solution per capture (0: not tested). Only the ranking is used: z_j of a
// down-weighted capture does not follow the null distribution (its own
// points hardly steer the fit), so the decision stays with the
// least-squares test. The variance factor stays fixed over the rounds at
// `sigma0` (the stated a-priori sigma0, else sigma0^ of the least-squares
// fit): estimated from the weighted fit it would shrink with the weights,
// T_j would not, and z_j = T_j / w_j would grow without bound from round
// to round when every capture is offset (a model error).
std::vector<double> RobustCaptureRanking(const CalibrationProblemInput& work,
                                         const SystemState& start, double sigma0,
                                         const CalibrationOptions& options,
                                         const OutlierRejectionOptions& rejection) {
  const bool a_priori = rejection.a_priori_sigma0 > 0.0;
  std::vector<double> weight(work.captures.size(), 1.0);
  std::vector<double> z(work.captures.size(), 0.0);
  SystemState state = start;
  constexpr int kRounds = 10;
  double largest_change = 1.0;
  std::vector<CaptureTest> least_squares;
  std::vector<size_t> previous;  // the standing-out captures and the first of the last round
  double previous_spread = 0.0;
  int settled_rounds = 0;  // rounds in a row with the outcome of the round before
  for (int round = 0; round <= kRounds && largest_change > 0.01; ++round) {
    CalibrationProblemInput weighted = work;
    for (size_t j = 0; j < weighted.captures.size(); ++j) {
      CaptureObservations& capture = weighted.captures[j];
      if (capture.weights.empty()) capture.weights.assign(capture.points.size(), 1.0);
      for (double& w : capture.weights) w *= weight[j];
    }
    if (round > 0) {
      weighted.start = state;
      const StatusOr<CalibrationResult> fit = Calibrate(weighted, options);
      if (!fit.ok()) break;
      state = fit->state;
    }
    const StatusOr<Snooping> snooping = Snoop(weighted, state, options, sigma0, true);
    if (!snooping.ok()) break;
    largest_change = 0.0;
    const int r = snooping->redundancy;
    const double m = static_cast<double>(std::max<size_t>(1, snooping->captures.size()));
    for (const CaptureTest& test : snooping->captures) {
      const size_t j = static_cast<size_t>(test.capture);
      z[j] = test.test.T / (weight[j] * test.test.q);
    }
    // What the tests take from the ranking settled: the same captures
    // standing out (of the least-squares tests, round 0's), the same first,
    // the spread within 5 % of the round before, two rounds in a row.
    if (round == 0) least_squares = snooping->captures;
    double spread = 1.0;
    std::vector<size_t> outcome;
    for (const CaptureTest* test : StandingOut(least_squares, z, rejection.capture_alpha,
                                               rejection.min_offset_px, &spread)) {
      outcome.push_back(static_cast<size_t>(test->capture));
    }
    std::sort(outcome.begin(), outcome.end());
    outcome.push_back(static_cast<size_t>(std::max_element(z.begin(), z.end()) - z.begin()));
    const bool same = outcome == previous && std::abs(spread - previous_spread) <= 0.05 * spread;
    settled_rounds = same ? settled_rounds + 1 : 0;
    if (settled_rounds == 2) break;
    previous = outcome;
    previous_spread = spread;
    for (const CaptureTest& test : snooping->captures) {
      const size_t j = static_cast<size_t>(test.capture);
      const double dof = a_priori || r <= test.test.q ? kInfiniteDegreesOfFreedom : r - test.test.q;
      const double c = FDistributionQuantile(1.0 - rejection.capture_alpha / m, test.test.q, dof);
      const double next = 1.0 / (1.0 + z[j] / c);
      largest_change = std::max(largest_change, std::abs(next - weight[j]) / weight[j]);
      weight[j] = next;
    }
  }
  return z;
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
  if (!(stated_precision_px > 0.0) || !(robust_start_factor > 0.0)) {
    return fail("stated_precision_px and robust_start_factor must be > 0");
  }
  if (!(capture_alpha > 0.0 && capture_alpha < 1.0)) return fail("capture alpha must be in (0, 1)");
  if (!(max_systematic_fraction >= 0.0 && max_systematic_fraction <= 1.0)) {
    return fail("max_systematic_fraction must be in [0, 1]");
  }
  if (!(sigma0_warning_alpha > 0.0 && sigma0_warning_alpha < 1.0)) {
    return fail("sigma0 warning alpha must be in (0, 1)");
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
    return GrossErrorScreening{std::move(fit), input, false, {}};
  };
  if (!rejection.enabled) {
    if (!first.ok()) return first.status();
    return unscreened(std::move(first).value());
  }
  const bool a_priori = rejection.a_priori_sigma0 > 0.0;
  const double stated = a_priori ? rejection.a_priori_sigma0 : rejection.stated_precision_px;
  // Only the capture-level test fails at the plain fit: no robust start.
  bool robust_start = true;
  if (first.ok()) {
    const StatusOr<Snooping> snooping = Snoop(input, first->state, options,
                                              rejection.a_priori_sigma0, rejection.capture_test);
    if (!snooping.ok()) return unscreened(std::move(first).value());
    const double critical =
        Critical(rejection, snooping->points.size(), snooping->redundancy, a_priori);
    // Many gross errors inflate sigma0^ and hide each other from Pope's
    // test; sigma0^ far above the stated precision starts the robust fit too.
    const std::vector<const CaptureTest*> significant = HolmSignificant(
        snooping->captures, 1.0, rejection.capture_alpha, rejection.min_offset_px);
    const bool points_fail = AnyAbove(snooping->points, critical);
    if (first->sigma0 <= rejection.robust_start_factor * stated) {
      if (!points_fail && significant.empty()) return unscreened(std::move(first).value());
      // A capture offset that explains more than any single point: no robust start.
      robust_start = points_fail && (significant.empty() ||
                                     !CaptureBeforePoints(*significant.front(),
                                                          snooping->captures.size(), *snooping,
                                                          a_priori));
    }
  }

  Rejector rejector(input, rejection);
  SystemState state = first.ok() ? first->state : input.start;
  // Without a robust start the first round's fit is the plain fit.
  std::optional<CalibrationResult> carried;
  if (!robust_start) carried = *first;
  if (robust_start) {
    const StatusOr<SystemState> robust =
        RobustFit(input, options, rejection.robust_scale * stated);
    if (robust.ok()) {
      // Robust sigma: q_i ~ sigma^2 chi^2(2) for the inliers, median 2 ln 2.
      const StatusOr<Snooping> snooping = Snoop(input, *robust, options, 1.0);
      if (snooping.ok() && !snooping->points.empty()) {
        std::vector<double> q;
        for (const PointTest& point : snooping->points) q.push_back(point.q);
        std::nth_element(q.begin(), q.begin() + static_cast<std::ptrdiff_t>(q.size() / 2),
                         q.end());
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
  }

  // At most this many captures rejected by the capture-level test.
  int num_nonempty = 0;
  for (const CaptureObservations& capture : input.captures) num_nonempty += !capture.points.empty();
  const int max_systematic = static_cast<int>(
      std::floor(rejection.max_systematic_fraction * static_cast<double>(num_nonempty)));
  std::vector<std::string> warnings;
  StatusOr<CalibrationResult> result = Status::Error("not run");
  for (int round = 0; round < rejection.max_rounds; ++round) {
    rejector.Work().start = state;
    if (carried) {
      result = std::move(*carried);
      carried.reset();
    } else {
      result = Calibrate(rejector.Work(), options);
    }
    if (!result.ok()) {
      return result.status().WithPrefix("after rejecting " +
                                        std::to_string(rejector.Points().size()) +
                                        " point(s) and " +
                                        std::to_string(rejector.Captures().size()) +
                                        " capture(s) as gross errors: ");
    }
    state = result->state;
    const StatusOr<Snooping> snooping = Snoop(rejector.Work(), state, options,
                                              rejection.a_priori_sigma0, rejection.capture_test);
    if (!snooping.ok()) break;
    const double critical =
        Critical(rejection, snooping->points.size(), snooping->redundancy, a_priori);
    // The capture-level test, the most significant capture first; it goes
    // before the points when it explains more than the worst point does.
    std::vector<const CaptureTest*> significant = HolmSignificant(
        snooping->captures, 1.0, rejection.capture_alpha, rejection.min_offset_px);
    // Several significant: the capture-level robust fit ranks them, and the
    // spread of all captures' offsets there tells a model error (every
    // capture offset) from gross errors (a few).
    std::vector<double> z;
    double spread = 1.0;
    const size_t plainly_significant = significant.size();
    if (significant.size() > 1) {
      z = RobustCaptureRanking(rejector.Work(), state, a_priori ? stated : result->sigma0,
                               options, rejection);
      significant = StandingOut(snooping->captures, z, rejection.capture_alpha,
                                rejection.min_offset_px, &spread);
    }
    const std::string against_spread =
        spread > 1.0 ? ", tested against the spread of all captures' offsets (" +
                           Format("%.3g", spread) +
                           " times the noise: a model error, see robocal discover)"
                     : std::string();
    const bool points_fail = AnyAbove(snooping->points, critical);
    const bool capture_first =
        !significant.empty() && rejector.NumSystematic() < max_systematic &&
        (!points_fail || CaptureBeforePoints(*significant.front(), snooping->captures.size(),
                                             *snooping, a_priori));
    if (capture_first) {
      // Several captures significant at once may mask each other: the one
      // to reject first is the significant one the robust ranking puts first.
      const CaptureTest* worst = significant.front();
      std::string how;
      if (significant.size() > 1) {
        for (const CaptureTest* test : significant) {
          if (z[static_cast<size_t>(test->capture)] > z[static_cast<size_t>(worst->capture)]) {
            worst = test;
          }
        }
        how = " (of " + std::to_string(significant.size()) +
              " significant captures the first of the capture-level robust fit, z = " +
              Format("%.3g", z[static_cast<size_t>(worst->capture)]) + ")";
      }
      rejector.RejectSystematic(
          worst->capture, "systematic offset of the whole capture rejected: " +
                              DescribeOffset(*worst, snooping->captures.size(),
                                             rejection.capture_alpha) +
                              how + against_spread);
    } else if (points_fail) {
      if (!rejector.Reject(snooping->points, critical, false)) break;
    } else {
      if (spread > 1.0 && plainly_significant > significant.size()) {
        warnings.push_back(
            "warning: " + std::to_string(plainly_significant) + " of " +
            std::to_string(snooping->captures.size()) +
            " captures have a significant systematic offset (image shift, rotation or scale), "
            "spread over the captures (" + Format("%.3g", spread) +
            " times the noise) rather than in a few: a model error (lens, robot), not gross "
            "errors; robocal discover looks for it");
      }
      if (!significant.empty()) {
        std::string names;
        for (const CaptureTest* test : significant) {
          names += (names.empty() ? "" : ", ") + Label(input, test->capture) + " (p = " +
                   Format("%.2g", test->test.p_value) + ")";
        }
        warnings.push_back(
            "warning: a systematic offset (image shift, rotation or scale) remains in " +
            std::to_string(significant.size()) + " more capture(s): " + names + "; " +
            std::to_string(rejector.NumSystematic()) + " rejected already, at most " +
            std::to_string(max_systematic) +
            " are: so many point to a model error (lens, robot) rather than gross errors");
      }
      break;
    }
    if (round + 1 == rejection.max_rounds) {
      warnings.push_back("warning: gross-error rejection stopped after " +
                         std::to_string(rejection.max_rounds) + " rounds");
    }
  }
  result->rejected_points = rejector.Points();
  result->rejected_captures = rejector.Captures();
  return GrossErrorScreening{std::move(result).value(), rejector.Work(), true,
                             std::move(warnings)};
}

StatusOr<std::vector<CaptureOffsetTest>> TestCaptureOffsets(const CalibrationProblemInput& input,
                                                            const SystemState& state,
                                                            const CalibrationOptions& options,
                                                            double a_priori_sigma0) {
  const StatusOr<Snooping> snooping = Snoop(input, state, options, a_priori_sigma0, true);
  if (!snooping.ok()) return snooping.status();
  std::vector<CaptureOffsetTest> tests;
  for (const CaptureTest& capture : snooping->captures) {
    tests.push_back({capture.capture, Label(input, capture.capture), capture.test, capture.rms_px});
  }
  return tests;
}

std::string Sigma0Warning(double sigma0, double stated_sigma, int redundancy, double alpha,
                          const std::string& unit) {
  if (!(stated_sigma > 0.0) || redundancy < 1 || !std::isfinite(sigma0)) return "";
  // Under H0 sigma0^2 / sigma^2 = (v^T P v / sigma^2) / r ~ chi^2(r) / r = F(r, inf).
  const double ratio = sigma0 * sigma0 / (stated_sigma * stated_sigma);
  const double limit =
      FDistributionQuantile(1.0 - alpha, static_cast<double>(redundancy), kInfiniteDegreesOfFreedom);
  if (!(ratio > limit)) return "";
  return "warning: sigma0 = " + Format("%.4g", sigma0) + " " + unit +
         " is significantly above the stated point precision " + Format("%g", stated_sigma) +
         " " + unit + " (sigma0^2 / sigma^2 = " + Format("%.4g", ratio) + " > F(" +
         Format("%g", 1.0 - alpha) + "; " + std::to_string(redundancy) + ", inf) = " +
         Format("%.4g", limit) + " at the redundancy " + std::to_string(redundancy) +
         "): gross errors or a model error remain";
}

void NoteGrossErrors(const OutlierRejectionOptions& rejection, bool tested,
                     const std::vector<std::string>& warnings, CalibrationResult* result) {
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
  result->notes.insert(result->notes.end(), warnings.begin(), warnings.end());
  WarnAboutSigma0(rejection, result);
}

StatusOr<CalibrationResult> CalibrateWithOutlierRejection(
    const CalibrationProblemInput& input, const CalibrationOptions& options,
    const OutlierRejectionOptions& rejection) {
  StatusOr<GrossErrorScreening> screening = ScreenGrossErrors(input, options, rejection);
  if (!screening.ok()) return screening.status();
  NoteGrossErrors(rejection, screening->tested, screening->warnings, &screening->fit);
  return std::move(screening->fit);
}

}  // namespace robocal
